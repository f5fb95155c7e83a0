#!/usr/bin/env bash
# The lap-joint studies of issue 5, each a sweep (apps/scripts/sweep.py) whose table (CSV,
# Markdown) and plot (PNG) are copied to apps/validation/joints/<study>.*:
#
#   capacity_e25, capacity_e40   the shipped scenes at full resolution (5 layers; softening xx
#                    bonds, 20 kJ/m^2; yy bonds at 50 MPa; the Lanczos step at 0.9; the restart
#                    over one transit):
#                    capacity against the tests and the paper's DEM, the failure mode; the run's
#                    pictures are copied as <scene>_*.png
#   fast_e25         fewer steps: the 25 mm joint as shipped at 0.5, 1 and 2 m/s (the capacity's
#                    error and the run time of a faster grip)
#   restart_e25, restart_e40  the scenes' quasi-static check: the grip holds after each break
#                    (Loading/hold after break = 1) and restarts over one wave transit
#                    (Loading/restart ramp = 1); 5 layers, 0.5 and 0.25 m/s
#   rate_e25_hold    the same check with the restart at the start-up ramp's rate (five
#                    transits, restart ramp 0), the scenes' until 2026-12-16
#   rate_e40_hold    the same for the 40 mm joint
#   bolt_mass_e40, time_step_e40  the 40 mm joint's capacity against the bolt's mass (0.03 kg,
#                    and the 3.06 x the Gershgorin step gave it) and against the time step (the
#                    scene's Lanczos step and the Gershgorin one)
#   fracture_e25, fracture_e40  the joints with softening xx bonds, fracture energy 35 kJ/m^2 (what
#                    puts the holed plate within 1.3 % of its test with the plates' strengths):
#                    capacity, failure mode, pictures as fracture_e25_*.png ...; 15 and
#                    32 minutes
#   fracture_rate_e25  the same 25 mm joint at 0.5 and 0.25 m/s: its halving check
#   fig19_e25_shipped  the paper's Fig. 19 step with the shipped scene (its model and control; yy
#                    55 MPa, the scenes' until 2026-12-17):
#                    the 25 mm joint against sigma_nzz (20, 40, 60, 100 MPa), sigma_szz out of the
#                    way (1e4 MPa); 10 minutes a run at one thread beside another, 29 at 20 MPa
#   fig20_e40_shipped  its Fig. 20 step: the 40 mm scene against sigma_szz (20, 60, 100, 150 MPa;
#                    100 MPa is capacity_e40's run); 12-67 minutes a run at one thread
#   fit_interlaminar  the two above, then the paper's fit (apps/scripts/fit_interlaminar.py) on
#                    their equilibrium capacities, written to fit_interlaminar.txt
#   fig20_e40_yy50   the Fig. 20 step with the scene since 2026-12-17 at 60, 100 (capacity_e40's
#                    run) and 150 MPa
#   layers_e25_cleavage  the scene since 2026-12-17 at 3 and 5 layers (5 is capacity_e25's run)
#   fig19_e25_cleavage  the Fig. 19 step with the scenes since 2026-12-17 (yy bonds at 50 MPa),
#                    where the 25 mm joint cleaves
#   layers_e25_shipped  the 25 mm scene at 3, 5 and 7 ball layers (5 is capacity_e25's run):
#                    capacity, error against the test, wall time (7 layers: 90 minutes at one
#                    thread beside another run)
#   fracture_energy_e25, fracture_energy_e40  the fit of the scenes' xx fracture energy: the
#                    joints (Table 3's in-plane strengths) at 20 kJ/m^2 (the scenes' value) and
#                    23.5 kJ/m^2, the 25 mm one also at 27 kJ/m^2, where it cleaves; 25-40 min a
#                    run at one thread
#   fracture_energy_e25_shipped, fracture_energy_e40_shipped  the same fit with the scenes'
#                    control (Lanczos step, the bolt's own mass, restart over one transit) and
#                    Table 3's yy strength: the joints at 20 and 27 kJ/m^2, the 25 mm one also at
#                    23.5 kJ/m^2; 11-22 minutes a run at one thread
#   yy_strength_e25, yy_strength_e40  the scenes against the yy bonds' strength (45, 50, 52.5 and
#                    55 MPa; the 40 mm joint at 50 and 55): where the 25 mm joint cleaves, and
#                    that the 40 mm one does not move; 7-14 minutes a run at one thread
#   plates_fit_e25, plates_fit_e40  the joints with the plates' whole calibration: their fitted
#                    in-plane strengths (318.6 / 54.4 / 44.7 MPa) and the xx fracture energy
#                    35 kJ/m^2; interlaminar 60 / 100 MPa
#   fig20_e40_fracture  the paper's Fig. 20 step with the plates' calibration: the 40 mm joint
#                    against sigma_szz (30, 60 MPa; 100 MPa is plates_fit_e40), stopped 0.4 mm of
#                    grip travel past the peak (not yet run to its end: about an hour a run)
#   fig19_e25_fracture  the paper's Fig. 19 step with those softening xx bonds: the 25 mm joint
#                    against sigma_nzz (20, 40 MPa), sigma_szz out of the way (1e4 MPa); the
#                    60 MPa point, at sigma_szz 100 MPa, is fracture_e25
#
# Studies made under the earlier control (no hold, the kinetic-energy control at 1e-4, as the
# scenes were until 2026-12-12) and with the brittle bond (the scenes' until 2026-12-16), kept with
# both pinned (`legacy`) so that their tables stay what they say; not yet redone:
#   layers_e25       3, 5 and 7 ball layers: peak, error against the test, wall time
#   literal_e25      the paper's E read as the overlap (25 mm, end distance 12.5 mm), to show why
#                    the scenes read it as the end distance
#   rate_e25         grip velocity 0.5, 0.25, 0.125, 0.0625 m/s at equilibrium ratio 1e-4
#   rate_e25_settled 3 layers, 0.5 and 0.25 m/s, equilibrium ratio 1e-6
#   capacity_e25_settled  5 layers, equilibrium ratio 1e-6 (about half an hour)
#   fig19_e25        the paper's Fig. 19 step of its fit (Section 4.2): capacity of the 25 mm joint
#                    against the interlaminar normal strength, the interlaminar shear strength
#                    out of the way (1e4 MPa)
#   fig20_e40        its Fig. 20 step: capacity of the 40 mm joint against the interlaminar shear
#                    strength (cohesion), the normal strength at 60 MPa
#
# Usage: apps/scripts/joint_studies.sh [STUDY...]   (default: all, about twelve hours on two cores;
# a 5-layer joint runs 7 (25 mm) and 9 (40 mm) minutes at two threads as the scenes run it (the
# Lanczos step, the restart over one transit), 11 and 18 with the old restart, 14 to 35 minutes
# with softening xx bonds and the Gershgorin step, 7 to 10 with the brittle bond, 3 to 5 under the
# legacy control).
# Needs the build (./setup.sh) and /usr/bin/python3 with matplotlib; FDEM=path runs another fdem
# binary. The per-run results stay under results/joint_studies/; a sweep reuses a run of the
# same inputs already there (sweep.py --resume), so an interrupted study picks up where it
# stopped, and a run that two studies share (the shipped scene: capacity, rate 0.5 m/s, 5 layers,
# sigma_szz = 100 MPa) can be copied from one study's directory into the other's.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
fdem="${FDEM:-$root/build/apps/fdem}"
[[ -x "$fdem" ]] || { echo "joint_studies.sh: $fdem not built; run ./setup.sh" >&2; exit 2; }
out="$root/results/joint_studies"
keep="$root/apps/validation/joints"
mkdir -p "$out" "$keep"

sweep() { # study scene entry values [sweep.py options...]
  local study="$1" scene="$2" entry="$3" values="$4"
  shift 4
  /usr/bin/python3 apps/scripts/sweep.py "apps/scenes/$scene.prm" --entry "$entry" \
    --values "$values" --output "$out/$study" --fdem "$fdem" --set "Output/snapshots=0" --resume "$@"
  for ext in csv md png; do
    cp "$out/$study/sweep.$ext" "$keep/$study.$ext"
  done
}

# Every study here was made with the joint scenes' own strengths until 2026-12-18 (fitted to the
# two joints: xx 330 MPa softening with 20 kJ/m^2, yy 50 MPa, xy 50 MPa; now the one material's,
# materials/extren500.prm, and the joints are its prediction: calibrate_strengths.py predict):
# every control below starts with them pinned.
joints_fit=(--set "Bond strength/xx/normal strength=330e6"
            --set "Bond strength/xx/fracture energy=20e3"
            --set "Bond strength/yy/normal strength=50e6"
            --set "Bond strength/xy/normal strength=50e6")
# Every study but capacity_*, restart_*, yy_strength_*, *_cleavage and fig20_e40_yy50 was made
# with Table 3's yy strength, 55 MPa, the scenes' until 2026-12-17 (now 50 MPa, at which the 25 mm
# joint cleaves): they pin it.
yy55=(--set "Bond strength/yy/normal strength=55e6")
# The hold with the restart at the start-up ramp's rate (the scenes' control until 2026-12-16),
# spelled out so that --resume never takes a run made under another; below it the control before
# the hold (docs/validation/quasi_static.md), and its kinetic-energy setting at 1e-6.
hold=("${joints_fit[@]}" --set "Loading/hold after break=1" --set "Loading/equilibrium ratio=0"
      --set "Loading/restart ramp=0" "${yy55[@]}")
# The scenes' control since 2026-12-16: the restart over one transit; and with the yy strength
# pinned at 55 MPa, for the studies made with it.
hold_restart1=("${joints_fit[@]}" --set "Loading/hold after break=1"
               --set "Loading/equilibrium ratio=0" --set "Loading/restart ramp=1")
restart1_yy55=("${hold_restart1[@]}" "${yy55[@]}")
# The scenes as shipped (the one material), their control spelled out for --resume.
shipped=(--set "Loading/hold after break=1" --set "Loading/equilibrium ratio=0"
         --set "Loading/restart ramp=1")
# Every study but the scenes' own checks (capacity_*, restart_*, rate_e*_hold, bolt_mass_e40,
# time_step_e40) was made with the Gershgorin step, the scenes' until they took the Lanczos one
# (2026-12-16; docs/theory.md, Time integration and the stable step): they pin it.
gershgorin=(--set "Solver/time step bound=gershgorin")
hold_gershgorin=("${hold[@]}" "${gershgorin[@]}")
# Those studies were made with the brittle bond, which the scenes had until 2026-12-16: they pin it.
brittle=(--set "Bond strength/xx/fracture energy=0" "${gershgorin[@]}" "${yy55[@]}")
# The material's strengths are tied to its 5-layer lattice (Bond strength/calibrated ball radius);
# the studies at other resolutions take them there as a study.
any_lattice=(--set "Bond strength/calibrated ball radius=0")
legacy=("${joints_fit[@]}" --set "Loading/hold after break=0" --set "Loading/equilibrium ratio=1e-4"
        "${brittle[@]}")
settled=("${joints_fit[@]}" --set "Loading/hold after break=0" --set "Loading/equilibrium ratio=1e-6"
         "${brittle[@]}")
# The plate scenes' in-plane strengths (fitted to the three plate tests, apps/scenes/plate_hole.prm)
# in place of Table 3's, the calibration that the xx fracture energy was fitted with.
plates_fit=(--set "Bond strength/xx/normal strength=318.6e6"
            --set "Bond strength/yy/normal strength=54.4e6"
            --set "Bond strength/xy/normal strength=44.7e6")

keep_run() { # run_dir name pictures...: a run's pictures and summary as apps/validation/joints/<name>_*
  local run_dir="$1" name="$2"
  shift 2
  for png in "$@"; do
    cp "$run_dir/$png.png" "$keep/${name}_$png.png"
  done
  cp "$run_dir/summary.json" "$keep/${name}_summary.json"
}

run_study() {
  case "$1" in
    capacity_e25 | capacity_e40)
      local scene="joint_${1#capacity_}"
      sweep "$1" "$scene" "Lattice/layers through thickness" 5 "${hold_restart1[@]}"
      keep_run "$out/$1/00_5" "$scene" load_displacement damage_map damage_top damage_side \
        damage_sections ;;
    capacity_e25_settled)
      sweep capacity_e25_settled joint_e25 "Loading/equilibrium ratio" 1e-6 \
        "${joints_fit[@]}" --set "Loading/hold after break=0" "${brittle[@]}" ;;
    literal_e25)
      sweep literal_e25 joint_e25 "Joint/lap length" 0.025 "${legacy[@]}" \
        --set "Geometry/length=0.111" --set "Loading/gauge length=0.045"
      cp "$out/literal_e25/00_0.025/damage_map.png" "$keep/literal_e25_damage_map.png" ;;
    rate_e25)
      sweep rate_e25 joint_e25 "Loading/grip velocity" 0.5,0.25,0.125,0.0625 "${legacy[@]}" \
        --x-label "grip velocity (m/s), no hold, equilibrium ratio 1e-4" ;;
    rate_e25_hold)
      sweep rate_e25_hold joint_e25 "Loading/grip velocity" 0.5,0.25 "${hold[@]}" \
        --x-label "grip velocity (m/s), hold after break 1" ;;
    rate_e40_hold)
      sweep rate_e40_hold joint_e40 "Loading/grip velocity" 0.5,0.25 "${hold[@]}" \
        --x-label "grip velocity (m/s), hold after break 1" ;;
    fast_e25)
      sweep fast_e25 joint_e25 "Loading/grip velocity" 0.5,1,2 "${shipped[@]}" \
        --set "Output/plots=false" --x-label "grip velocity (m/s), the scene's control" ;;
    restart_e25 | restart_e40)
      sweep "$1" "joint_${1#restart_}" "Loading/grip velocity" 0.5,0.25 "${hold_restart1[@]}" \
        --x-label "grip velocity (m/s), hold after break 1, restart ramp 1" ;;
    bolt_mass_e40)
      # 0.0918884 kg: the mass the Gershgorin step gave the bolt (3.06 x), the scenes' until
      # 2026-12-16
      sweep bolt_mass_e40 joint_e40 "Joint/bolt mass" 0.03,0.0918884 "${hold[@]}" \
        --x-label "bolt mass (kg), the scene's Lanczos step" ;;
    time_step_e40)
      # 0: the scene's automatic step (1.964e-7 s); 1.6527e-7 s: the Gershgorin step's
      sweep time_step_e40 joint_e40 "Solver/time step" 0,1.6527204851045865e-07 "${hold[@]}" \
        --x-scale 1e9 --x-label "time step (ns; 0: automatic, 196 ns), bolt 0.03 kg" ;;
    rate_e25_settled)
      sweep rate_e25_settled joint_e25 "Loading/grip velocity" 0.5,0.25 \
        --set "Lattice/layers through thickness=3" "${any_lattice[@]}" "${settled[@]}" \
        --x-label "grip velocity (m/s), 3 layers, equilibrium ratio 1e-6" ;;
    layers_e25)
      sweep layers_e25 joint_e25 "Lattice/layers through thickness" 3,5,7 "${legacy[@]}" "${any_lattice[@]}" \
        --x-label "ball layers through the thickness" ;;
    fig19_e25)
      sweep fig19_e25 joint_e25 "Bond strength/interlaminar/normal strength" \
        10e6,20e6,40e6,100e6 "${legacy[@]}" --set "Bond strength/interlaminar/cohesion=1e10" \
        --x-scale 1e-6 --x-label "interlaminar normal strength sigma_nzz (MPa)" ;;
    fig20_e40)
      sweep fig20_e40 joint_e40 "Bond strength/interlaminar/cohesion" \
        20e6,60e6,100e6,150e6 "${legacy[@]}" \
        --x-scale 1e-6 --x-label "interlaminar shear strength sigma_szz (MPa)" ;;
    fracture_e25 | fracture_e40)
      local scene="joint_${1#fracture_}"
      sweep "$1" "$scene" "Bond strength/xx/fracture energy" 35e3 "${hold_gershgorin[@]}" \
        --x-scale 1e-3 --x-label "fracture energy of the xx bonds (kJ/m^2 of bond section)"
      keep_run "$out/$1/00_35e3" "$1" load_displacement damage_top damage_sections ;;
    fracture_energy_e25 | fracture_energy_e40)
      local values=20e3,23.5e3
      [[ $1 == fracture_energy_e25 ]] && values=20e3,23.5e3,27e3
      sweep "$1" "joint_${1#fracture_energy_}" "Bond strength/xx/fracture energy" "$values" "${hold_gershgorin[@]}" \
        --x-scale 1e-3 --x-label "fracture energy of the xx bonds (kJ/m^2 of bond section)" ;;
    fracture_energy_e25_shipped | fracture_energy_e40_shipped)
      local scene="${1#fracture_energy_}" values=20e3,27e3
      [[ $1 == fracture_energy_e25_shipped ]] && values=20e3,23.5e3,27e3
      sweep "$1" "joint_${scene%_shipped}" "Bond strength/xx/fracture energy" "$values" \
        "${restart1_yy55[@]}" \
        --x-scale 1e-3 --x-label "fracture energy of the xx bonds (kJ/m^2 of bond section)" ;;
    yy_strength_e25 | yy_strength_e40)
      local values=50e6,55e6
      [[ $1 == yy_strength_e25 ]] && values=45e6,50e6,52.5e6,55e6
      sweep "$1" "joint_${1#yy_strength_}" "Bond strength/yy/normal strength" "$values" \
        "${hold_restart1[@]}" --x-scale 1e-6 --x-label "yy bond normal strength sigma_nyy (MPa)" ;;
    fig19_e25_fracture)
      sweep fig19_e25_fracture joint_e25 "Bond strength/interlaminar/normal strength" \
        20e6,40e6 "${hold_gershgorin[@]}" --set "Bond strength/interlaminar/cohesion=1e10" \
        --set "Bond strength/xx/fracture energy=35e3" \
        --x-scale 1e-6 --x-label "interlaminar normal strength sigma_nzz (MPa), xx fracture energy 35 kJ/m^2" ;;
    plates_fit_e25 | plates_fit_e40)
      local scene="joint_${1#plates_fit_}"
      sweep "$1" "$scene" "Bond strength/xx/fracture energy" 35e3 "${hold_gershgorin[@]}" "${plates_fit[@]}" \
        --x-scale 1e-3 --x-label "fracture energy of the xx bonds (kJ/m^2), the plates' strengths"
      keep_run "$out/$1/00_35e3" "$1" load_displacement damage_top damage_side damage_sections ;;
    fig20_e40_fracture)
      sweep fig20_e40_fracture joint_e40 "Bond strength/interlaminar/cohesion" 30e6,60e6 \
        "${hold_gershgorin[@]}" "${plates_fit[@]}" --set "Bond strength/xx/fracture energy=35e3" \
        --set "Loading/stop travel after peak=0.4e-3" \
        --x-scale 1e-6 --x-label "interlaminar shear strength sigma_szz (MPa), the plates' calibration" ;;
    fig19_e25_shipped)
      sweep fig19_e25_shipped joint_e25 "Bond strength/interlaminar/normal strength" \
        20e6,40e6,60e6,100e6 "${restart1_yy55[@]}" \
        --set "Bond strength/interlaminar/cohesion=1e10" \
        --x-scale 1e-6 --x-label "interlaminar normal strength sigma_nzz (MPa), sigma_szz 1e4 MPa" ;;
    fig19_e25_cleavage)
      sweep fig19_e25_cleavage joint_e25 "Bond strength/interlaminar/normal strength" \
        20e6,40e6,60e6,100e6 "${hold_restart1[@]}" \
        --set "Bond strength/interlaminar/cohesion=1e10" \
        --x-scale 1e-6 --x-label "interlaminar normal strength sigma_nzz (MPa), sigma_szz 1e4 MPa, yy 50 MPa" ;;
    fig20_e40_shipped)
      sweep fig20_e40_shipped joint_e40 "Bond strength/interlaminar/cohesion" \
        20e6,60e6,100e6,150e6 "${restart1_yy55[@]}" \
        --x-scale 1e-6 --x-label "interlaminar shear strength sigma_szz (MPa), sigma_nzz 60 MPa" ;;
    fit_interlaminar)
      run_study fig19_e25_shipped
      run_study fig20_e40_shipped
      /usr/bin/python3 apps/scripts/fit_interlaminar.py "$keep/fig19_e25_shipped.csv" \
        "$keep/fig20_e40_shipped.csv" | tee "$keep/fit_interlaminar.txt" ;;
    layers_e25_shipped)
      sweep layers_e25_shipped joint_e25 "Lattice/layers through thickness" 3,5,7 \
        "${restart1_yy55[@]}" "${any_lattice[@]}" --x-label "ball layers through the thickness" ;;
    fig20_e40_yy50)
      sweep fig20_e40_yy50 joint_e40 "Bond strength/interlaminar/cohesion" 60e6,100e6,150e6 \
        "${hold_restart1[@]}" \
        --x-scale 1e-6 --x-label "interlaminar shear strength sigma_szz (MPa), sigma_nzz 60 MPa, yy 50 MPa" ;;
    layers_e25_cleavage)
      sweep layers_e25_cleavage joint_e25 "Lattice/layers through thickness" 3,5 \
        "${hold_restart1[@]}" "${any_lattice[@]}" --x-label "ball layers through the thickness, yy 50 MPa" ;;
    fracture_rate_e25)
      sweep fracture_rate_e25 joint_e25 "Loading/grip velocity" 0.5,0.25 "${hold_gershgorin[@]}" \
        --set "Bond strength/xx/fracture energy=35e3" \
        --x-label "grip velocity (m/s), hold after break 1, xx fracture energy 35 kJ/m^2" ;;
    *)
      echo "joint_studies.sh: unknown study '$1' (capacity_e25, capacity_e40, literal_e25," \
        "capacity_e25_settled, rate_e25_hold, rate_e25, rate_e25_settled, layers_e25, fig19_e25," \
        "fig20_e40, fracture_e25, fracture_e40, fracture_rate_e25, fig19_e25_fracture," \
        "plates_fit_e25, plates_fit_e40, fig20_e40_fracture, fracture_energy_e25," \
        "fracture_energy_e40, rate_e40_hold, fast_e25, restart_e25, restart_e40, bolt_mass_e40," \
        "time_step_e40, fig19_e25_shipped, fig20_e40_shipped, fit_interlaminar," \
        "layers_e25_shipped, fracture_energy_e25_shipped, fracture_energy_e40_shipped," \
        "yy_strength_e25, yy_strength_e40, fig19_e25_cleavage, layers_e25_cleavage," \
        "fig20_e40_yy50)" >&2
      exit 2 ;;
  esac
}

studies=("$@")
[[ ${#studies[@]} -gt 0 ]] ||
  studies=(capacity_e25 capacity_e40 rate_e25_hold layers_e25 capacity_e25_settled fig19_e25
           fig20_e40 rate_e25 rate_e25_settled literal_e25 fracture_e25 fracture_e40
           fracture_rate_e25 fig19_e25_fracture plates_fit_e25 plates_fit_e40
           fig20_e40_fracture fracture_energy_e25 fracture_energy_e40 rate_e40_hold
           fast_e25 restart_e25 restart_e40 bolt_mass_e40 time_step_e40 fit_interlaminar
           layers_e25_shipped fracture_energy_e25_shipped fracture_energy_e40_shipped
           yy_strength_e25 yy_strength_e40 fig19_e25_cleavage layers_e25_cleavage
           fig20_e40_yy50)
for s in "${studies[@]}"; do
  run_study "$s"
done
