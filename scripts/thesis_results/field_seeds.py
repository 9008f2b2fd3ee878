# mean of link1..3 mean errors, seeds 1-5, Table 7.1 configurations
import json
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for kind in ['ideal','field','fused']:
  for f in ['light','heavy']:
    v=[]
    for s in range(1,6):
        d=json.load(open(f'{RUNS}/seeds/{kind}_{f}_s{s}/summary.json'))
        assert d['status']=='ok'
        m=d['metrics']; v.append(sum(m[f'link{k}_error_mean_m'] for k in (1,2,3))/3)
    print(kind,f,' / '.join('%.3f'%x for x in v),'min %.3f max %.3f mean %.3f'%(min(v),max(v),sum(v)/5))
