import json,sys
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for f in sys.argv[1:]:
    d=json.load(open(f)); pr=d['per_run']
    print(f, 'success_rate',d['success_rate'],'ci95',[round(x,3) for x in d['success_rate_ci95']],'successes',d['successes'],'/',d['runs'])
    for k in ['catch_net_along_m','catch_relative_speed_mps','catch_edge_distance_m','start_lead_s','uav1_peak_tension_n','uav2_peak_tension_n','miss_distance_m']:
        v=[p[k] for p in pr if p.get(k) is not None]
        if v: print('  %s: min %.3f median %.3f max %.3f (n=%d)'%(k,min(v),sorted(v)[len(v)//2],max(v),len(v)))
    from collections import Counter
    print('  abort reasons',Counter(p['abort_reason'] for p in pr),'defects',Counter(p['defect'] for p in pr),'caught',Counter(p['caught'] for p in pr))
