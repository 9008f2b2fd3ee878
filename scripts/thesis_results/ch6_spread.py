# tension spread (max-min)/mean of the three wire tensions by phase, ch6_circle
import csv
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
r=list(csv.DictReader(open(f'{RUNS}/ch6_circle/log.csv')))
def sp(row):
    T=[float(row[f'cable{i}.tension']) for i in (1,2,3)]; return (max(T)-min(T))/(sum(T)/3)*100
ph={'t<2':lambda t:t<2,'2<=t<18.19 (accel)':lambda t:2<=t<18.19,'18.19-25.15 (const)':lambda t:18.19<=t<25.15,'t>=25.15 (decel/stop)':lambda t:t>=25.15}
for k,f in ph.items():
    v=[sp(x) for x in r if f(float(x['t']))]; print(k,'max spread %.1f %%'%max(v))
