# detection details of the fault runs
import csv
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
r=list(csv.DictReader(open(f'{RUNS}/ch8_fault_overweight/log.csv')))
for k in (1,2):
    t=next(float(x['t']) for x in r if float(x['t'])>=16 and float(x[f'uav{k}.ctrl.load_kg'])>1.5)
    print('overweight: uav%d load cell > 1.5 kg first at t=%.3f'%(k,t))
r=list(csv.DictReader(open(f'{RUNS}/ch8_fault_rtk/log.csv')))
prev=None
for x in r:
    t=float(x['t'])
    if 15.9<=t<=17.3:
        v=(x['uav2.ctrl.rtk_fix'],x['uav2.nav.fix'])
        if v!=prev: print('rtk:',t,'uav2.ctrl.rtk_fix',v[0],'uav2.nav.fix',v[1]); prev=v
for d,col in [('ch8_fault_link','uav1.ctrl.link_age.fw'),('ch8_fault_link_pair','uav1.ctrl.link_age.uav2')]:
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    x=next(x for x in r if float(x['t'])>=16.9 and float(x[col])>0.5)
    print(d,'first logged',col,'> 0.5 s at t=',x['t'],'age',x[col])
