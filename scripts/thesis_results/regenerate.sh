#!/bin/bash
# Regenerates every slung number of docs/thesis-results.md, one simulation at a time, from the
# repository root. Usage: bash scripts/thesis_results/regenerate.sh
#   SLUNG (default build/slung), OUT (default runs/thesis): the run folders, which the scripts
#   in scripts/thesis_results/ read (RUNS=OUT) for the numbers marked "(log: X.py)".
set -e
cd "$(dirname "$0")/../.."
SLUNG=${SLUNG:-build/slung}
OUT=${OUT:-runs/thesis}
R() { local name=$1; shift; "$SLUNG" run "$@" --out "$OUT/$name" >/dev/null; }
REF="--set controller.reference.omega=1 --set controller.reference.v_max=3 --set controller.reference.a_max=1.5 --set controller.reference.j_max=3"
LIN="--set controller.reference.omega=1 --set controller.reference.v_max=1000 --set controller.reference.a_max=1000 --set controller.reference.j_max=1000"
OFF="--set controller.shaper.enabled=false --set controller.delayed_feedback.enabled=false --set controller.sigmoid.enabled=false"
# Chapter 3
R ch3_step scenarios/ch3_step.yaml
R ch3_step_damped scenarios/ch3_step_damped.yaml
R fig3_4_zeta1.5 scenarios/ch3_step.yaml $REF --set controller.reference.zeta=1.5
R fig3_4_zeta1 scenarios/ch3_step.yaml $REF --set controller.reference.zeta=1
R fig3_4_linear scenarios/ch3_step.yaml $LIN --set controller.reference.zeta=1.5
R fig3_4_linear_zeta1 scenarios/ch3_step.yaml $LIN --set controller.reference.zeta=1
R fig3_4_w2_zeta1.5 scenarios/ch3_step.yaml --set controller.reference.omega=2 --set controller.reference.zeta=1.5 --set controller.reference.v_max=3 --set controller.reference.a_max=1.5 --set controller.reference.j_max=3
R fig3_4_w2.5_zeta1.5 scenarios/ch3_step.yaml --set controller.reference.omega=2.5 --set controller.reference.zeta=1.5 --set controller.reference.v_max=3 --set controller.reference.a_max=1.5 --set controller.reference.j_max=3
R fig3_10_shaper scenarios/ch3_step_damped.yaml --set controller.delayed_feedback.enabled=false --set controller.sigmoid.enabled=false
R fig3_12_df scenarios/ch3_step_damped.yaml --set controller.shaper.enabled=false --set controller.sigmoid.enabled=false
R fig3_11_shaper_df scenarios/ch3_step_damped.yaml --set controller.sigmoid.enabled=false
R ch3_step_rtk scenarios/ch3_step_rtk.yaml
R ch3_step_rtk_fused scenarios/ch3_step_rtk_fused.yaml
R ch3_step_rtk_undamped scenarios/ch3_step_rtk.yaml $OFF
R ch3_step_rtk_fused_undamped scenarios/ch3_step_rtk_fused.yaml $OFF
R ch3_step_rtk_extrap scenarios/ch3_step_rtk.yaml --set sensors.nav.mode=extrapolate
R ch3_step_rtk_extrap_undamped scenarios/ch3_step_rtk.yaml --set sensors.nav.mode=extrapolate $OFF
R ch3_figure8 scenarios/ch3_figure8.yaml
R ch3_figure8_damped scenarios/ch3_figure8_damped.yaml
# Chapter 5
R ch5_formation scenarios/ch5_formation.yaml
R ch5_transport scenarios/ch5_transport.yaml
R ch5_transport_uncapped scenarios/ch5_transport.yaml --set controller.transport.speed_max=1000 --set controller.transport.accel_max=1000
R ch5_transport_uncapped_t8 scenarios/ch5_transport.yaml --set controller.transport.speed_max=1000 --set controller.transport.accel_max=1000 --set controller.transport.start=8.1
R ch5_transport_speed_uncapped scenarios/ch5_transport.yaml --set controller.transport.speed_max=1000
R ch5_transport_rate_uncapped scenarios/ch5_transport.yaml --set controller.transport.accel_max=1000
# Chapter 6
R ch6_circle scenarios/ch6_circle.yaml
R ch6_circle_line scenarios/ch6_circle_line.yaml
R fig6_4_profile scenarios/ch6_circle.yaml --set controller.speed.v0=1 --set controller.speed.v_max=4 --set controller.speed.accel_end=3 --set controller.speed.decel_start=7 --set controller.speed.stop=10 --set sim.duration=20
# Chapter 7
R ch7_design1 scenarios/ch7_design1.yaml
R ch7_design2 scenarios/ch7_design2.yaml
R ch7_design2_rtk scenarios/ch7_design2_rtk.yaml
R ch7_design2_rtk_fused scenarios/ch7_design2_rtk_fused.yaml
R ch7_design2_outage scenarios/ch7_design2_outage.yaml
for f in light heavy; do
  R ch7_field_$f scenarios/ch7_field_$f.yaml
  R ch7_field_${f}_fused scenarios/ch7_field_${f}_fused.yaml
  R ch7_field_${f}_ideal scenarios/ch7_field_${f}_ideal.yaml
  R field_${f}_rtkv scenarios/ch7_field_$f.yaml --set sensors.nav.velocity=navigation
  R field_${f}_raw scenarios/ch7_field_$f.yaml --set sensors.nav.velocity=navigation --set sensors.nav.mode=raw
  for s in 1 2 3 4 5; do
    R seeds/field_${f}_s$s scenarios/ch7_field_$f.yaml --seed $s
    R seeds/ideal_${f}_s$s scenarios/ch7_field_${f}_ideal.yaml --seed $s
    R seeds/fused_${f}_s$s scenarios/ch7_field_${f}_fused.yaml --seed $s
  done
done
/usr/bin/python3 scripts/thesis_results/design2_phase_margin.py > "$OUT/design2_phase_margin.txt"
# Chapter 8
R ch8_recovery scenarios/ch8_recovery.yaml
# Issue 14.2: before the fix (the Chapter 7 formation gains, open loop), and the pull it needed
C7="--set formation.k=4 --set formation.Lambda=[2,2,2]"
R ch8_recovery_ch7gains scenarios/ch8_recovery.yaml $C7
R ch8_recovery_pull scenarios/ch8_recovery.yaml $C7 --set coordinator.along_gain=0.5
for rc in 10 15 20 30 60; do
  R ch8_rc$rc scenarios/ch8_recovery.yaml --set runway.r_c=$rc
  R ch8_ch7gains_rc$rc scenarios/ch8_recovery.yaml --set runway.r_c=$rc $C7
done
for vr in 2 3 5 6; do
  R ch8_vrel$vr scenarios/ch8_recovery.yaml --set coordinator.v_rel=$vr
  R ch8_ch7gains_vrel$vr scenarios/ch8_recovery.yaml --set coordinator.v_rel=$vr $C7
done
R ch8_gust_miss scenarios/ch8_gust_miss.yaml
for f in pilot battery link link_pair rtk overweight; do R ch8_fault_$f scenarios/ch8_fault_$f.yaml; done
"$SLUNG" sweep scenarios/ch8_recovery.yaml --seeds 20 --jobs 1 --out "$OUT/sweep_ch8_recovery" >/dev/null
"$SLUNG" sweep scenarios/ch8_gust_miss.yaml --seeds 20 --jobs 1 --out "$OUT/sweep_ch8_gust_miss" >/dev/null
"$SLUNG" sweep scenarios/ch8_gust_miss.yaml --seeds 20 --jobs 1 --keep-runs --out "$OUT/sweep_ch8_gust_miss_kept" >/dev/null
R ch8_field scenarios/ch8_field.yaml
"$SLUNG" sweep scenarios/ch8_field.yaml --seeds 200 --jobs 1 --out "$OUT/sweep_ch8_field" >/dev/null
echo "done: $OUT"
