# where the outer loop of the reference model stops saturating (k1 = omega/(4 zeta))
import csv
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d,z in [('fig3_4_zeta1.5',1.5),('fig3_4_zeta1',1.0)]:
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    k1=1/(4*z)
    vm=max(r,key=lambda x:float(x['ref.raw.v.x']))
    x=float(vm['ref.raw.p.x'])
    t3=next(float(y['t']) for y in r if k1*(20-float(y['ref.raw.p.x']))<3)
    print(d,'k1=%.4f; v_max/k1=%.1f m; at peak t=%s x=%.3f, k1(20-x)=%.3f; tau1 drops below 3 m/s at t=%.2f'%(k1,3/k1,vm['t'],x,k1*(20-x),t3))
