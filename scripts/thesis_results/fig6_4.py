import csv
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
r=list(csv.DictReader(open(f'{RUNS}/fig6_4_profile/log.csv')))
for g0 in [0,1.5,3,5,7,8.5,9.9]:
    x=min(r,key=lambda x:abs(float(x['ref.gamma'])-g0))
    print('gamma %.3f speed %.4f t %.2f'%(float(x['ref.gamma']),float(x['ref.speed']),float(x['t'])))
