# The table of interleaved.sh's runs: per model and resolution, the distance stage of every bone's field and
# of the K nearest in each of the three pairs, the ratio of each pair, and the median ratio.
import json, os, statistics, sys
here = os.path.dirname(os.path.abspath(__file__))
tag = sys.argv[1] + '-' if len(sys.argv) > 1 else ''
def stage(f):
    return json.load(open(f))['rows'][0]['stages']['anatomic distance']['median_s']
print("| model | res | all bones (3 runs) | K = 4 (3 runs) | ratio per pair | median ratio |")
print("|---|---:|---|---|---|---:|")
for m in ['Farmer', 'Swat', 'Witch', 'Medieval']:
    for res in [384, 512]:
        k0 = [stage(f'{here}/interleaved-{tag}{m}-{res}-k0-{n}.json') for n in (1, 2, 3)]
        ka = [stage(f'{here}/interleaved-{tag}{m}-{res}-kauto-{n}.json') for n in (1, 2, 3)]
        r = [a / b for a, b in zip(k0, ka)]
        print(f"| {m} | {res} | {' / '.join(f'{x:.3f}' for x in k0)} | {' / '.join(f'{x:.3f}' for x in ka)} | "
              f"{' / '.join(f'{x:.2f}' for x in r)} | **{statistics.median(r):.2f}** |")
