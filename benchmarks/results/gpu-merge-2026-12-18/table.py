# The before/after table of RESULTS.md section 16 from the aiw_bench JSON files of this folder.
import json
import os
def load(f):
    out = {}
    for row in json.load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), f)))['rows']:
        st = row['stages']['anatomic distance']
        out[(row['model'], row['resolution'])] = (st['median_s'], st['device_ms'], row['bind_total']['median_s'])
    return out
b, a, r, z, z2 = (load(f) for f in ['before-kauto.json', 'after-kauto.json', 'after2-kauto.json',
                                     'after-k0.json', 'after2-k0.json'])
print("| model | res | all bones (1st / 2nd) | K=4 before | reached only | + registers | all ÷ K=4 now (1st / 2nd) | bind all (2nd) | bind K=4 before / now |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for k in b:
    print(f"| {k[0]} | {k[1]} | {z[k][0]:.3f} / {z2[k][0]:.3f} | {b[k][0]:.3f} | {a[k][0]:.3f} | {r[k][0]:.3f} | "
          f"**{z[k][0] / r[k][0]:.2f}** / **{z2[k][0] / r[k][0]:.2f}** | {z2[k][2]:.3f} | {b[k][2]:.3f} / {r[k][2]:.3f} |")
