#!/usr/bin/env bash
# chuteflow and LAMMPS side by side on the same problem (issue #4; docs/performance.md, the table of issue #23):
# the default case's settled cap (18,462 spheres of 4-6 mm, density 2900, k_n = k_s = 1200 N/m,
# e = 0.75, tan phi, tan delta, our automatic time step) just after the cap is lifted, on a
# 40 degree incline given as tilted gravity over a floor plane with the 80 x 160 x 10 mm dam
# block at P1. Both codes start from one LAMMPS data file in the chute frame (s, y, n) and run
# STEPS steps. Prints particle-steps per second of each configuration, the ratio of ours to
# LAMMPS's best, peak memory of each, and checks that both move the centre of mass alike.
#
#   bench/compare_lammps.sh [STEPS = 2000]
#
# Environment: BUILD (default build/lammps; the bench is built there first), SCRATCH (default
# runs/bench/lammps: data file, inputs and logs; never the source tree), COM_TOLERANCE (relative,
# default 0.01), LMP (default lmp), SKINS (LAMMPS skins, m, default "0.001 0.005"), RANKS
# (default "1 2"), THREADS (ours, default "1 2"), MPIRUN_FLAGS (extra mpirun flags, e.g.
# "--mca mpi_yield_when_idle 1" on a busy machine, the counterpart of OMP_WAIT_POLICY=passive).
set -euo pipefail

steps=${1:-2000}
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$repo/build/lammps}
scratch=${SCRATCH:-$repo/runs/bench/lammps}
tolerance=${COM_TOLERANCE:-0.01}
lmp=${LMP:-lmp}
skins=${SKINS:-0.001 0.005}
ranks=${RANKS:-1 2}
threads=${THREADS:-1 2}
command -v "$lmp" >/dev/null || { echo "compare_lammps: '$lmp' not found (scripts/install-deps installs lammps)" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "compare_lammps: /usr/bin/time is needed for the peak memory" >&2; exit 2; }

# Build (or bring up to date) the bench in its own build directory.
[[ -f $build/CMakeCache.txt ]] || cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target bench_dem_plane >/dev/null
bench=$build/bench/bench_dem_plane
mkdir -p "$scratch"
load() { cut -d' ' -f1-3 /proc/loadavg; }

# 1. The shared state and the parameter map (settles once, then reuses the data file).
"$bench" prepare "$scratch"

# 2. The LAMMPS input: the same model (parameters from params.lmp).
cat >"$scratch/in.chute" <<'EOF'
# chuteflow's default case in LAMMPS (bench/compare_lammps.sh): x = s, y = y, z = n.
units           si
atom_style      sphere
boundary        m m m
comm_modify     vel yes
include         params.lmp
read_data       settled.data
pair_style      gran/hooke/history ${kn} ${kt} ${gamman} ${gammat} ${xmu} 1 limit_damping
pair_coeff      * *
neighbor        ${skin} bin
neigh_modify    delay 0 every 1 check yes
fix             gravity all gravity ${g} chute ${zeta_deg}
fix             floor all wall/gran hooke/history ${kn} ${kt} ${gamman_wall} ${gammat_wall} ${xmu_wall} 1 zplane 0.0 NULL
region          dam block ${dam_s0} ${dam_s1} ${dam_y0} ${dam_y1} ${dam_n0} ${dam_n1} side out units box
fix             dam all wall/gran/region hooke/history ${kn} ${kt} ${gamman_wall} ${gammat_wall} ${xmu_wall} 1 region dam
fix             integrate all nve/sphere
timestep        ${dt}
compute         cm all com
thermo_style    custom step atoms c_cm[1] c_cm[2] c_cm[3]
thermo_modify   format float %.12e lost error
thermo          ${nsteps}
balance         1.0 shift xyz 10 1.05
run             ${nsteps}
EOF

declare -A rate rss ds dy dn
best_lammps=0
best_lammps_name=""
# Peak memory of a LAMMPS run: the sum over ranks of each rank's maximum resident set.
for r in $ranks; do
  for skin in $skins; do
    name="lammps_np${r}_skin${skin}"
    echo "LAMMPS: $r MPI rank(s), skin $skin m, $steps steps (load average $(load)) ..."
    # shellcheck disable=SC2086,SC2016 # MPIRUN_FLAGS is a list of words; $0, $@ expand in bash -c
    (cd "$scratch" && OMP_NUM_THREADS=1 mpirun --allow-run-as-root ${MPIRUN_FLAGS:-} -np "$r" -x OMP_NUM_THREADS \
      bash -c 'exec /usr/bin/time -f "MAXRSS_KB %M" -o "$0.${OMPI_COMM_WORLD_RANK:-0}" "$@"' "time.$name" \
      "$lmp" -in in.chute -var skin "$skin" -var nsteps "$steps" -log "log.$name" -screen none) ||
      { echo "compare_lammps: LAMMPS failed; see $scratch/log.$name" >&2; exit 3; }
    loop=$(awk '/^Loop time of/ {print $4, $9, $12}' "$scratch/log.$name")
    read -r seconds nsteps_run natoms <<<"$loop"
    rate[$name]=$(awk -v t="$seconds" -v s="$nsteps_run" -v n="$natoms" 'BEGIN {printf "%.6e", n * s / t}')
    rss[$name]=$(cat "$scratch"/time."$name".* | awk '/MAXRSS_KB/ {s += $2} END {print s}')
    rm -f "$scratch"/time."$name".*
    # Centre of mass at steps 0 and N (the thermo lines), chute frame.
    read -r "ds[$name]" "dy[$name]" "dn[$name]" < <(awk -v n="$steps" '
      $1 == "Step" {on = 1; next}
      on && $1 == 0 {x0 = $3; y0 = $4; z0 = $5}
      on && $1 == n {printf "%.9e %.9e %.9e\n", $3 - x0, $4 - y0, $5 - z0; exit}' "$scratch/log.$name")
    printf '  %s: %.3e particle-steps/s (%s s loop), peak memory %.1f MB\n' "$name" "${rate[$name]}" "$seconds" \
      "$(awk -v k="${rss[$name]}" 'BEGIN {print k / 1024}')"
    if awk -v a="${rate[$name]}" -v b="$best_lammps" 'BEGIN {exit !(a > b)}'; then
      best_lammps=${rate[$name]}
      best_lammps_name=$name
    fi
  done
done

# 3. Ours: the same state and steps, with 1 and 2 OpenMP threads.
for t in $threads; do
  name="chuteflow_t${t}"
  echo "chuteflow: $t thread(s), $steps steps (load average $(load)) ..."
  out=$(OMP_NUM_THREADS=$t /usr/bin/time -f "MAXRSS_KB %M" -o "$scratch/time.$name" "$bench" run "$scratch" "$steps" "$t")
  echo "$out" | grep -v '^RESULT' | sed 's/^/  /'
  read -r "rate[$name]" "ds[$name]" "dy[$name]" "dn[$name]" < <(echo "$out" | awk '/^RESULT/ {print $3, $7, $9, $11}')
  rss[$name]=$(awk '/MAXRSS_KB/ {print $2}' "$scratch/time.$name")
  rm -f "$scratch/time.$name"
done

# 4. Summary.
echo
echo "== $steps steps, $(awk '/^Loop time of/ {print $12; exit}' "$scratch/log.$best_lammps_name") particles; load average now $(load)"
printf '%-28s %14s %10s %12s %12s %12s\n' configuration particle-steps/s "peak MB" "ds (m)" "dy (m)" "dn (m)"
for name in $(printf '%s\n' "${!rate[@]}" | sort); do
  printf '%-28s %14.4e %10.1f %12.5e %12.5e %12.5e\n' "$name" "${rate[$name]}" \
    "$(awk -v k="${rss[$name]}" 'BEGIN {print k / 1024}')" "${ds[$name]}" "${dy[$name]}" "${dn[$name]}"
done
echo "LAMMPS best: $best_lammps_name, ${best_lammps} particle-steps/s"
status=0
for t in $threads; do
  name="chuteflow_t${t}"
  awk -v a="${rate[$name]}" -v b="$best_lammps" -v n="$name" \
    'BEGIN {printf "ratio %s / LAMMPS best = %.2f (acceptance: >= 2.0)\n", n, a / b}'
done
if [[ -n ${rate[chuteflow_t1]:-} && -n ${rate[chuteflow_t2]:-} ]]; then
  awk -v a="${rate[chuteflow_t2]}" -v b="${rate[chuteflow_t1]}" \
    'BEGIN {printf "thread scaling chuteflow_t2 / chuteflow_t1 = %.2f (acceptance: >= 1.7)\n", a / b}'
fi
# Centre of mass: the displacement vectors of each of our runs against LAMMPS's best run,
# |d_ours - d_lammps| / |d_lammps| <= COM_TOLERANCE (1 %). Why 1 %: the parameter map is not
# exact (LAMMPS damps every pair with gamma_n at the mean m*, ours with c_n of the pair's own m*;
# LAMMPS walls may pull), and perturbing LAMMPS alone by more than these differences moves its
# centre of mass by 0.2 - 0.4 % over 2000 steps (gamma_n x 1.41: 0.33 %; wall mu +7 %: 0.27 %;
# particle mu +7 %: 0.40 %), while a gravity tilt off by 0.5 degree moves it by 1.05 %: 1 %
# passes the map's differences and fails a wrong incline, missing wall or wrong units. Measured
# with the pre-optimisation kernel: 0.16 % (2000 steps). Short runs are closer to the limit: at
# 100 - 200 steps the displacement is mostly the elastic release of the pack (0.05 - 0.2 mm) and
# the difference 0.9 - 0.4 %. Over many more steps the flows decorrelate (granular flow is
# chaotic); set COM_TOLERANCE for long runs.
ref=$best_lammps_name
for t in $threads; do
  name="chuteflow_t${t}"
  awk -v a="${ds[$name]}" -v b="${dy[$name]}" -v c="${dn[$name]}" \
    -v x="${ds[$ref]}" -v y="${dy[$ref]}" -v z="${dn[$ref]}" -v tol="$tolerance" -v n="$name" -v r="$ref" 'BEGIN {
      d = sqrt((a - x)^2 + (b - y)^2 + (c - z)^2); l = sqrt(x^2 + y^2 + z^2);
      printf "centre of mass: %s moved (%.4e, %.4e, %.4e) m, %s (%.4e, %.4e, %.4e) m: difference %.3f %% of the displacement (tolerance %.3g %%) %s\n",
        n, a, b, c, r, x, y, z, 100 * d / l, 100 * tol, (d <= tol * l ? "OK" : "FAILED");
      exit !(d <= tol * l)}' || status=1
done
exit $status
