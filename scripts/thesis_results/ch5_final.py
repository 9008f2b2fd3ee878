# final attitude of uav1 and tensions, ch5_formation
import csv,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
row=list(csv.DictReader(open(f'{RUNS}/ch5_formation/log.csv')))[-1]
print('t',row['t'],'roll %.3f pitch %.3f deg'%(math.degrees(float(row['uav1.att.roll'])),math.degrees(float(row['uav1.att.pitch']))))
print('load p', [round(float(row['load.p.'+c]),4) for c in 'xyz'], 'tensions',[round(float(row['cable%d.tension'%i]),3) for i in (1,2,3)])
