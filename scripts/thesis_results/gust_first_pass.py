import json,glob
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
res=[]
for f in sorted(glob.glob(f'{RUNS}/sweep_ch8_gust_miss_kept/seed_*/summary.json')):
    m=json.load(open(f))['metrics']; res.append((f.split('/')[-2],int(m['miss_count']),int(m['caught_count'])))
print(res); print('first-pass misses',sum(1 for r in res if r[1]>0),'of',len(res))
