# supervisor mode / gain changes with the time to impact, and the catch kinematics
import csv,json,math,sys
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    prev=None
    for x in r:
        v=(x['sup.mode'],x['sup.gain'])
        if v!=prev: print(d,x['t'],'mode',v[0],'gain',v[1],'tti',x['sup.time_to_impact']); prev=v
    S=json.load(open(f'{RUNS}/{d}/summary.json')); tc=S['metrics'].get('catch_time_s')
    if tc:
        x=min(r,key=lambda x:abs(float(x['t'])-tc))
        print(d,'at catch t',x['t'],'fw.v',[round(float(x['fw.v.'+c]),2) for c in 'xyz'],'net.v',[round(float(x['net.v.'+c]),2) for c in 'xyz'],'net att deg',[round(math.degrees(float(x['net.att.'+c])),1) for c in ('roll','pitch','yaw')],'ref.v.x %.3f'%float(x['ref.v.x']))
