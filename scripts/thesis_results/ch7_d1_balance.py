# Design 1 final row: wire force on each vehicle vs the formation input u and the integral delta
import csv,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
row=list(csv.DictReader(open(f'{RUNS}/ch7_design1/log.csv')))[-1]
for k in (1,2,3):
    a=[float(row[f'cable{k}.a.'+c]) for c in 'xyz']; b=[float(row[f'cable{k}.b.'+c]) for c in 'xyz']
    T=float(row[f'cable{k}.tension']); d=[bb-aa for aa,bb in zip(a,b)]; n=math.sqrt(sum(x*x for x in d))
    f=[T*x/n for x in d]
    u=[float(row[f'uav{k}.ctrl.u.'+c]) for c in 'xyz']; dl=[float(row[f'uav{k}.ctrl.delta.'+c]) for c in 'xyz']
    print('uav%d tension %.2f N, wire force on uav %s N, |horizontal| %.2f N; |u| %.2f N u %s; delta %s'%(k,T,[round(x,2) for x in f],math.hypot(f[0],f[1]),math.sqrt(sum(x*x for x in u)),[round(x,2) for x in u],[round(x,2) for x in dl]))
