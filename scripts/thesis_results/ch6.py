import csv,sys,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    tc=None; vmax=0; pe=[]
    for row in r:
        t=float(row['t']); g=[float(row[f'uav{k}.ctrl.gamma']) for k in (1,2,3)]
        ce=max(g)-min(g)
        if ce<0.01 and tc is None: tc=t
        if ce>=0.01: tc=None
        vmax=max(vmax,math.sqrt(sum(float(row['load.v.'+c])**2 for c in 'xyz')))
        pe.append((t,max(float(row[f'uav{k}.ctrl.path_error']) for k in (1,2,3))))
    tp=None
    for t,e in pe:
        if e<0.05 and tp is None: tp=t
        if e>=0.05: tp=None
    print(d,'coordination error < 1 cm from t=%s; path error < 5 cm from t=%s; max load speed %.3f; path err max after 5 s %.3f'%(tc,tp,vmax,max(e for t,e in pe if t>5)))
