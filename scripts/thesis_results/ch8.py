import csv,sys,math,json
import os
RUNS = os.environ.get('RUNS', 'runs/thesis')  # scripts/thesis_results/regenerate.sh's OUT
for d in sys.argv[1:]:
    S=json.load(open(f'{RUNS}/{d}/summary.json'))
    r=list(csv.DictReader(open(f'{RUNS}/{d}/log.csv')))
    ev={}
    for e in S['events']:
        ev.setdefault(e['kind']+':'+str(e.get('what','')),e['t'])
    tc=S['metrics'].get('catch_time_s')
    tstart=ev.get('mode:start'); tappr=ev.get('mode:approach')
    F=lambda x,k: float(x[k])
    g=9.81
    wait=[x for x in r if 3<=F(x,'t')<(tappr or 10)]
    w1=sum(F(x,'cable1.tension') for x in wait)/len(wait)/g; w2=sum(F(x,'cable2.tension') for x in wait)/len(wait)/g
    l1=sum(F(x,'uav1.ctrl.load_kg') for x in wait)/len(wait); l2=sum(F(x,'uav2.ctrl.load_kg') for x in wait)/len(wait)
    print(d, 'events', {k:round(v,2) for k,v in ev.items()})
    print('  waiting (t=3..approach): cable tension/g uav1 %.3f uav2 %.3f total %.3f kg; load cell %.3f %.3f kg'%(w1,w2,w1+w2,l1,l2))
    if tc:
        post=[x for x in r if tc<=F(x,'t')<=tc+3]
        p1=max(post,key=lambda x:F(x,'cable1.tension')); p2=max(post,key=lambda x:F(x,'cable2.tension'))
        print('  peak cable tension/g in 3 s after catch: uav1 %.3f kg at t=%.2f, uav2 %.3f kg at t=%.2f; load cell max %.3f %.3f'%(F(p1,'cable1.tension')/g,F(p1,'t'),F(p2,'cable2.tension')/g,F(p2,'t'),max(F(x,'uav1.ctrl.load_kg') for x in post),max(F(x,'uav2.ctrl.load_kg') for x in post)))
        tend=F(r[-1],'t')
        last=[x for x in r if F(x,'t')>=tend-1]
        fin=sum(F(x,'cable1.tension')+F(x,'cable2.tension') for x in last)/len(last)/g
        # settling: last time total outside +-10% of final
        ts=tc
        for x in r:
            if F(x,'t')>=tc:
                tot=(F(x,'cable1.tension')+F(x,'cable2.tension'))/g
                if abs(tot-fin)>0.1*fin: ts=F(x,'t')
        # per-vehicle final
        f1=sum(F(x,'cable1.tension') for x in last)/len(last)/g
        print('  final second total %.3f kg (uav1 %.3f, uav2 %.3f); total within +-10%% of it from t=%.2f (%.2f s after catch); run ends %.1f'%(fin,f1,fin-f1,ts,ts-tc,tend))
        row=min(r,key=lambda x:abs(F(x,'t')-tc))
        print('  at catch: fw v.x %.3f net v.x %.3f, fw.cross.y %.3f net.cross.y %.3f, fw.cross.z %.3f net.cross.z %.3f'%(F(row,'fw.v.x'),F(row,'net.v.x'),F(row,'fw.cross.y'),F(row,'net.cross.y'),F(row,'fw.cross.z'),F(row,'net.cross.z')))
    # cross-track tracking
    t0=tappr or 0; t1=tc or F(r[-1],'t')
    seg=[x for x in r if t0<=F(x,'t')<=t1]
    ey=[F(x,'net.cross.y')-F(x,'fw.cross.y') for x in seg]; ez=[F(x,'net.cross.z')-F(x,'fw.cross.z') for x in seg]
    gy=[F(x,'ref.cross.y')-F(x,'fw.cross.y') for x in seg]
    rms=lambda v: math.sqrt(sum(a*a for a in v)/len(v))
    print('  approach->catch: net-fw cross y rms %.3f max %.3f; z rms %.3f max %.3f; generator-fw y rms %.3f'%(rms(ey),max(map(abs,ey)),rms(ez),max(map(abs,ez)),rms(gy)))
    if tstart:
        seg2=[x for x in r if tstart<=F(x,'t')<=t1]
        ey2=[F(x,'net.cross.y')-F(x,'fw.cross.y') for x in seg2]
        print('  start->catch: net-fw cross y rms %.3f max %.3f'%(rms(ey2),max(map(abs,ey2))))
    seg3=[F(x,'fw.cross.y') for x in r if t1-10<=F(x,'t')<=t1]
    print('  fw.cross.y over the 10 s before catch: min %.3f max %.3f'%(min(seg3),max(seg3)))
