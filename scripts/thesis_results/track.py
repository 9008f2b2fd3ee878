import csv,sys,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=csv.DictReader(open(f'{RUNS}/{d}/log.csv'))
    E=[];T=[]
    for row in r:
        e=math.sqrt(sum((float(row['uav1.p.'+c])-float(row['ref.p.'+c]))**2 for c in 'xyz'))
        E.append(e);T.append(float(row['t']))
    m=max(E)
    print(d,'mean %.4f rms %.4f max %.4f at t=%.2f'%(sum(E)/len(E),math.sqrt(sum(e*e for e in E)/len(E)),m,T[E.index(m)]))
