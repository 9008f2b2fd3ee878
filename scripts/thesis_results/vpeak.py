import csv,sys,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=csv.DictReader(open(f'{RUNS}/{d}/log.csv'))
    vr=0;vu=0;ang=0
    for row in r:
        vr=max(vr,math.hypot(float(row['ref.v.x']),float(row['ref.v.y'])))
        vu=max(vu,math.hypot(float(row['uav1.v.x']),float(row['uav1.v.y'])))
        ang=max(ang,abs(float(row['load.theta_L'])),abs(float(row['load.phi_L'])))
    print(d,'max|ref.v| %.3f max|uav.v| %.3f max load angle %.3f rad'%(vr,vu,ang))
