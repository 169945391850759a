#!/usr/bin/env node
// Runs the Khronos glTF-Validator on one .glb/.gltf file.
// Prints "errors=N warnings=N infos=N hints=N" and the first messages; exits 1 when there are errors,
// 2 when the file cannot be read.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) { console.error('usage: validate_gltf.js FILE.glb|FILE.gltf'); process.exit(2); }
let data;
try { data = new Uint8Array(fs.readFileSync(file)); }
catch (e) { console.error(`cannot read ${file}: ${e.message}`); process.exit(2); }

validator.validateBytes(data, {
  uri: path.basename(file),
  maxIssues: 200,
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    const p = path.resolve(path.dirname(file), decodeURIComponent(uri));
    fs.readFile(p, (err, buf) => err ? reject(err.toString()) : resolve(new Uint8Array(buf)));
  }),
}).then((report) => {
  const i = report.issues;
  console.log(`errors=${i.numErrors} warnings=${i.numWarnings} infos=${i.numInfos} hints=${i.numHints}`);
  for (const m of i.messages.filter((m) => m.severity === 0).slice(0, 20)) {
    console.log(`  error ${m.code} at ${m.pointer || ''}: ${m.message}`);
  }
  process.exit(i.numErrors > 0 ? 1 : 0);
}, (err) => { console.error(`validator failed on ${file}: ${err}`); process.exit(2); });
