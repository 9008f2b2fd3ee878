# |theta_hat| per vehicle in the cruise (20-45 s), Table 7.1 runs
import csv,math,sys
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    out=[]
    for k in (1,2,3):
        n=[math.sqrt(sum(float(x[f'uav{k}.ctrl.theta_hat.'+c])**2 for c in 'xyz')) for x in r if 20<=float(x['t'])<45]
        out.append('uav%d mean %.2f max %.2f'%(k,sum(n)/len(n),max(n)))
    print(d,'|theta_hat| (N) cruise 20-45 s:',out)
