import csv,sys,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    tgt=(1,5,0)
    vd=0;vl=0;tilt=0;t_in=None;vt=[]
    for row in r:
        t=float(row['t'])
        vd=max(vd,math.sqrt(sum(float(row['uav1.ctrl.v_d.'+c])**2 for c in 'xyz')))
        vl=max(vl,math.sqrt(sum(float(row['load.v.'+c])**2 for c in 'xyz')))
        tilt=max(tilt,abs(float(row['uav1.att.roll'])),abs(float(row['uav1.att.pitch'])))
        e=math.sqrt(sum((float(row['load.p.'+c])-g)**2 for c,g in zip('xyz',tgt)))
        if e<0.05 and t_in is None: t_in=t
        if e>=0.05: t_in=None
        # velocity tracking error uav1
        vt.append(math.sqrt(sum((float(row['uav1.ctrl.v_d.'+c])-float(row['uav1.v.'+c]))**2 for c in 'xyz')))
    ts=[float(x['t']) for x in r]
    print(d,'max|v_d uav1| %.3f max|v_load| %.3f max tilt uav1 %.2f deg, load within 5 cm of target from t=%s, max|v_d-v| uav1 after 15 s %.3f'%(vd,vl,math.degrees(tilt),t_in,max(v for v,t in zip(vt,ts) if t>=15)))
