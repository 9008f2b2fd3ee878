# swing period after the stop in ch3_step (upward zero crossings of theta_L - mean)
import csv,math
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
r=list(csv.DictReader(open(f'{RUNS}/ch3_step/log.csv')))
t=[float(x['t']) for x in r]; th=[float(x['load.theta_L']) for x in r]
seg=[(a,b) for a,b in zip(t,th) if a>=12.39]
m=sum(b for a,b in seg)/len(seg)
zc=[a for (a,b),(c,d) in zip(seg,seg[1:]) if (b-m)<0<=(d-m)]
per=(zc[-1]-zc[0])/(len(zc)-1)
print('upward zero crossings',len(zc),'mean period %.3f s -> %.4f Hz; sqrt(g/L)/(2pi)=%.4f Hz'%(per,1/per,math.sqrt(9.81/4.2)/2/math.pi))
