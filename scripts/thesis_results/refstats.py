import csv,sys
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    r=csv.DictReader(open(f'{RUNS}/{d}/log.csv'))
    t=[];x=[];v=[];a=[]
    for row in r:
        t.append(float(row['t']));x.append(float(row['ref.raw.p.x']));v.append(float(row['ref.raw.v.x']));a.append(float(row['ref.raw.a.x']))
    vm=max(v); tv=t[v.index(vm)]
    hold=sum(1 for vv in v if vv>=0.999*3.0)*(t[1]-t[0])
    t95=next(tt for tt,xx in zip(t,x) if xx>=19.0)
    print(d,'vmax %.4f at t=%.2f xmax %.4f xfinal %.4f t(x>=19) %.2f time at >=2.997: %.2f s, amax %.3f amin %.3f'%(vm,tv,max(x),x[-1],t95,hold,max(a),min(a)))
