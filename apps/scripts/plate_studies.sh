#!/usr/bin/env bash
# The plate studies of issue 3 at the paper's resolution, each a sweep (apps/scripts/sweep.py) whose
# table (CSV, Markdown) and plot (PNG) are copied to apps/validation/plates/<study>.*:
#
#   rate_hole_material  quasi-static check of the holed plate with the one material
#                    (materials/extren500.prm): 0.5 and 0.25 m/s
#   fast_longitudinal, fast_transverse, fast_hole  fewer steps: each plate as shipped at 0.5, 1
#                    and 2 m/s (the capacity's error and the run time of a faster grip)
#   fig13_xx         longitudinal strength against the xx normal strength (the paper's Fig. 13),
#                    the rest of the material as shipped
#   fig13_yy         transverse strength against the yy normal strength (Fig. 13)
#   fig14_xy         holed-plate capacity against the xy normal strength (Fig. 14), with the
#                    material's softening xx bonds (the brittle curve is the calibration's own scan,
#                    calibrate_strengths.py)
#   fem_scf_p1, fem_scf_p2   continuum: the stress concentration at the hole of the wide plate
#                    (plate_hole_wide_fem) under mesh refinement, FE_Q(1) and FE_Q(2), against
#                    Lekhnitskii's infinite-plate value
#   fem_scf_coupon   the same for the paper's 25 mm coupon (plate_hole_fem): its finite-width value
#   fem_scf_orthotropic  a strongly orthotropic plate (T300/5208, E1/E2 = 17.6) refined locally round
#                    its hole, 0 to 5 levels (plate_hole_orthotropic_fem)
#   fem_scf_orthotropic_global  the same plate refined globally (4, 2, 1 mm): what local refinement saves
#
# Studies made with the plate scenes' own strengths until 2026-12-18 (fitted one by one, brittle:
# xx 318.6, yy 54.4, xy 44.7 MPa), kept with them pinned (`plates_fit`) so that their tables stay
# what they say:
#   rate_hole_hold   quasi-static check of the holed plate under the hold (Loading/hold after
#                    break = 1): 0.5, 0.25, 0.125 m/s
#   hold_hole        the hold's length: 1, 3 and 10 wave transits
#   fracture_hole    softening xx bonds: holed-plate capacity against the xx bonds' fracture energy
#                    (0, 14, 35 and 70 kJ/m^2), under the hold
#   fracture_hole_layers, fracture_hole_rate   at 35 kJ/m^2: 3, 5, 7 layers; 0.5 and 0.25 m/s
#   fracture_longitudinal  the plain longitudinal plate at 0 and 35 kJ/m^2
#   fracture_hole_xy  at 35 kJ/m^2: the holed plate against sigma_nxy (30, 40, 50 MPa)
# and, with the earlier control too (no hold, the kinetic-energy control at 1e-4, as the scenes
# were until 2026-12-12), the rate studies that found the problem:
#   rate_hole        grip velocity 0.5, 0.25, 0.125 and 0.0625 m/s, equilibrium ratio 1e-4
#   rate_hole_settled  0.5 and 0.25 m/s at equilibrium ratio 1e-6
#   fig14_xy_settled Fig. 14 at equilibrium ratio 1e-6: 35, 44.7 and 60 MPa
#
# Usage: apps/scripts/plate_studies.sh [STUDY...]   (default: all; a particle study takes 5 to 30
# minutes on two cores). Needs the build (./setup.sh) and /usr/bin/python3 with matplotlib; FDEM=path
# runs another fdem binary. The per-run results (summary.json, snapshots) stay under
# results/plate_studies/.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
fdem="${FDEM:-$root/build/apps/fdem}"
[[ -x "$fdem" ]] || { echo "plate_studies.sh: $fdem not built; run ./setup.sh" >&2; exit 2; }
out="$root/results/plate_studies"
keep="$root/apps/validation/plates"
mkdir -p "$out" "$keep"

sweep() { # study scene entry values [sweep.py options...]
  local study="$1" scene="$2" entry="$3" values="$4"
  shift 4
  /usr/bin/python3 apps/scripts/sweep.py "apps/scenes/$scene.prm" --entry "$entry" \
    --values "$values" --output "$out/$study" --fdem "$fdem" "$@"
  for ext in csv md png; do
    cp "$out/$study/sweep.$ext" "$keep/$study.$ext"
  done
}

# The rate studies: no snapshots or plots (only the peaks matter), runs already there reused.
# "hold" is the scenes' control, spelled out so that --resume never takes a run made under
# another; "legacy" is the control before the hold (docs/validation/quasi_static.md), "settled" the
# kinetic-energy control at 1e-6.
quick=(--set Output/snapshots=0 --set Output/plots=false --resume)
hold=(--set "Loading/hold after break=1" --set "Loading/equilibrium ratio=0"
      --set "Loading/restart ramp=0")
# The plate scenes' own strengths until 2026-12-18 (fitted one by one to the three plates, brittle;
# now the one material's, materials/extren500.prm): the studies made with them pin them.
plates_fit=(--set "Bond strength/xx/normal strength=318.6e6"
            --set "Bond strength/yy/normal strength=54.4e6"
            --set "Bond strength/xy/normal strength=44.7e6"
            --set "Bond strength/xx/fracture energy=0")
# The material's strengths are tied to its 5-layer lattice (Bond strength/calibrated ball radius);
# the studies at other resolutions take them there as a study.
any_lattice=(--set "Bond strength/calibrated ball radius=0")
legacy=(--set "Loading/hold after break=0" --set "Loading/equilibrium ratio=1e-4" "${plates_fit[@]}")
settled=(--set "Loading/hold after break=0" --set "Loading/equilibrium ratio=1e-6" "${plates_fit[@]}")

run_study() {
  case "$1" in
    rate_hole_material)
      sweep rate_hole_material plate_hole "Loading/grip velocity" 0.5,0.25 "${hold[@]}" \
        "${quick[@]}" --x-label "grip velocity (m/s), hold after break 1, the one material" ;;
    fast_longitudinal | fast_transverse | fast_hole)
      sweep "$1" "plate_${1#fast_}" "Loading/grip velocity" 0.5,1,2 "${hold[@]}" "${quick[@]}" \
        --x-label "grip velocity (m/s), hold after break 1" ;;
    fig13_xx)
      sweep fig13_xx plate_longitudinal "Bond strength/xx/normal strength" \
        290e6,315.509e6,340e6 "${hold[@]}" --resume --y stress --x-scale 1e-6 \
        --x-label "sigma_nxx (MPa)" ;;
    fig13_yy)
      sweep fig13_yy plate_transverse "Bond strength/yy/normal strength" \
        45e6,55e6,65e6 "${hold[@]}" --resume --y stress --x-scale 1e-6 \
        --x-label "sigma_nyy (MPa)" ;;
    fig14_xy)
      sweep fig14_xy plate_hole "Bond strength/xy/normal strength" \
        30e6,40e6,50e6,60e6 "${hold[@]}" --resume --x-scale 1e-6 \
        --x-label "sigma_nxy (MPa)" ;;
    fem_scf_p1)
      sweep fem_scf_p1 plate_hole_wide_fem "Mesh/element size" 0.004,0.002,0.001,0.0005 \
        --set "Mesh/degree=1" --x-scale 1e3 --x-label "element size at the hole (mm), FE_Q(1)" ;;
    fem_scf_p2)
      sweep fem_scf_p2 plate_hole_wide_fem "Mesh/element size" 0.004,0.002,0.001 \
        --set "Mesh/degree=2" --x-scale 1e3 --x-label "element size at the hole (mm), FE_Q(2)" ;;
    fem_scf_orthotropic)
      sweep fem_scf_orthotropic plate_hole_orthotropic_fem "Mesh/hole refinements" 0,1,2,3,4,5 \
        --x-label "levels of refinement round the hole (each halves its cells), FE_Q(2)" ;;
    fem_scf_orthotropic_global)
      sweep fem_scf_orthotropic_global plate_hole_orthotropic_fem "Mesh/element size" \
        0.004,0.002,0.001 --set "Mesh/hole refinements=0" --x-scale 1e3 \
        --x-label "element size at the hole (mm), refined globally, FE_Q(2)" ;;
    fem_scf_coupon)
      sweep fem_scf_coupon plate_hole_fem "Mesh/element size" 0.002,0.001,0.0005 \
        --set "Mesh/degree=2" --x-scale 1e3 --x-label "element size at the hole (mm), FE_Q(2)" ;;
    rate_hole)
      sweep rate_hole plate_hole "Loading/grip velocity" 0.5,0.25,0.125,0.0625 "${legacy[@]}" \
        "${quick[@]}" --x-label "grip velocity (m/s), no hold, equilibrium ratio 1e-4" ;;
    rate_hole_hold)
      sweep rate_hole_hold plate_hole "Loading/grip velocity" 0.5,0.25,0.125 "${hold[@]}" "${plates_fit[@]}" \
        "${quick[@]}" --x-label "grip velocity (m/s), hold after break 1" ;;
    hold_hole)
      sweep hold_hole plate_hole "Loading/hold after break" 1,3,10 \
        --set "Loading/equilibrium ratio=0" "${plates_fit[@]}" "${quick[@]}" \
        --x-label "hold after break (wave transits)" ;;
    rate_hole_settled)
      sweep rate_hole_settled plate_hole "Loading/grip velocity" 0.5,0.25 "${settled[@]}" \
        "${quick[@]}" --x-label "grip velocity (m/s), equilibrium ratio 1e-6" ;;
    fig14_xy_settled)
      sweep fig14_xy_settled plate_hole "Bond strength/xy/normal strength" 35e6,44.7e6,60e6 \
        "${settled[@]}" "${quick[@]}" --x-scale 1e-6 \
        --x-label "sigma_nxy (MPa), equilibrium ratio 1e-6" ;;
    fracture_hole)
      sweep fracture_hole plate_hole "Bond strength/xx/fracture energy" 0,14e3,35e3,70e3 \
        "${hold[@]}" "${plates_fit[@]}" "${quick[@]}" --x-scale 1e-3 \
        --x-label "fracture energy of the xx bonds (kJ/m^2 of bond section)"
      /usr/bin/python3 apps/scripts/plot_run.py "$out/fracture_hole/02_35e3" > /dev/null
      cp "$out/fracture_hole/02_35e3/damage_map.png" "$keep/damage_plate_hole_fracture.png" ;;
    fracture_hole_xy)
      sweep fracture_hole_xy plate_hole "Bond strength/xy/normal strength" 30e6,40e6,50e6 \
        "${hold[@]}" "${plates_fit[@]}" --set "Bond strength/xx/fracture energy=35e3" "${quick[@]}" --x-scale 1e-6 \
        --x-label "sigma_nxy (MPa), xx fracture energy 35 kJ/m^2" ;;
    fracture_hole_layers)
      sweep fracture_hole_layers plate_hole "Lattice/layers through thickness" 3,5,7 "${hold[@]}" "${plates_fit[@]}" \
        "${any_lattice[@]}" \
        --set "Bond strength/xx/fracture energy=35e3" "${quick[@]}" \
        --x-label "ball layers through the thickness, xx fracture energy 35 kJ/m^2" ;;
    fracture_hole_rate)
      sweep fracture_hole_rate plate_hole "Loading/grip velocity" 0.5,0.25 "${hold[@]}" "${plates_fit[@]}" \
        --set "Bond strength/xx/fracture energy=35e3" "${quick[@]}" \
        --x-label "grip velocity (m/s), xx fracture energy 35 kJ/m^2" ;;
    fracture_longitudinal)
      sweep fracture_longitudinal plate_longitudinal "Bond strength/xx/fracture energy" 0,35e3 \
        "${hold[@]}" "${plates_fit[@]}" "${quick[@]}" --y stress --x-scale 1e-3 \
        --x-label "fracture energy of the xx bonds (kJ/m^2 of bond section)" ;;
    *)
      echo "plate_studies.sh: unknown study '$1' (rate_hole_material," \
        "fast_longitudinal, fast_transverse, fast_hole," \
        "fig13_xx, fig13_yy, fig14_xy, fem_scf_p1, fem_scf_p2, fem_scf_coupon, fem_scf_orthotropic," \
        "fem_scf_orthotropic_global," \
        "rate_hole_hold, hold_hole, rate_hole, rate_hole_settled, fig14_xy_settled," \
        "fracture_hole, fracture_hole_layers, fracture_hole_rate, fracture_longitudinal," \
        "fracture_hole_xy)" >&2
      exit 2 ;;
  esac
}

studies=("$@")
[[ ${#studies[@]} -gt 0 ]] ||
  studies=(rate_hole_material fast_longitudinal fast_transverse fast_hole fig13_xx fig13_yy fig14_xy
           fem_scf_p1 fem_scf_p2 fem_scf_coupon fem_scf_orthotropic
           fem_scf_orthotropic_global rate_hole_hold hold_hole rate_hole
           rate_hole_settled fig14_xy_settled fracture_hole fracture_hole_layers fracture_hole_rate
           fracture_longitudinal fracture_hole_xy)
for s in "${studies[@]}"; do
  run_study "$s"
done
