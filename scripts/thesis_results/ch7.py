import csv,sys,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    def ve(row):
        vd=[float(row['ref.v.'+c]) if 'ref.v.x' in row else 0.0 for c in 'xyz']
        return max(math.sqrt(sum((float(row[f'uav{k}.v.'+c])-vd[i])**2 for i,c in enumerate('xyz'))) for k in (1,2,3))
    last=r[-1]
    tl=None
    for row in r:
        e=max(float(row[f'link{k}.error']) for k in (1,2,3))
        if e<0.05 and tl is None: tl=float(row['t'])
        if e>=0.05: tl=None
    tv=None
    for row in r:
        if ve(row)<0.01 and tv is None: tv=float(row['t'])
        if ve(row)>=0.01: tv=None
    print(d,'t_end',last['t'],'max|v_i-v_d| at end %.2e; |v-v_d|<1cm/s from t=%s; all link errors <5 cm from t=%s'%(ve(last),tv,tl), 'final dist', [round(float(last[f'link{k}.distance']),3) for k in (1,2,3)])
