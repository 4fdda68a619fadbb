#!/usr/bin/env bash
# Mutation check of the unit tests: realistic one-token bugs in the paper's equations, the
# cascade, PPO, the planner, the leg metrics, the statistics and the files' integrity checks, each
# applied alone to a copy of the working tree; the unit tests that mirror it must fail on every one.
#
#   bash scripts/mutants.sh              # every mutant; rewrites the block in docs/reliability.md
#   bash scripts/mutants.sh --only a,b   # just these ids (docs/reliability.md left alone)
#   bash scripts/mutants.sh --list       # the ids and what each changes
#   bash scripts/mutants.sh --check      # only that each original text is still found once
#
# On demand, not in CI (docs/reliability.md says how long it takes). Exit 0 when every mutant is
# caught, 1 when one survives or the unmutated tests fail, 2 on bad arguments or a mutant whose
# original text is not found exactly once (the list has gone stale against the code).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"

usage() {
  sed -n '6,9p' "$0" | sed 's/^#  */  /'
}

only="" list=0 check=0
while (($#)); do
  case "$1" in
    --only)
      [[ $# -ge 2 && -n "$2" ]] || { echo "mutants.sh: --only needs a comma-separated list of ids" >&2; exit 2; }
      only="$2"
      shift 2
      ;;
    --list) list=1; shift ;;
    --check) check=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "mutants.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

# One mutant per call: id, file, test binary, gtest filter (the tests that mirror the file),
# original text (exactly once in the file), replacement, what the bug is.
ids=() files=() targets=() filters=() originals=() replacements=() whats=()
mutant() {
  ids+=("$1") files+=("$2") targets+=("$3") filters+=("$4") originals+=("$5") replacements+=("$6")
  whats+=("$7")
}

# The paper's equations: Eq. 6 (PID law), Eq. 7 (normalisation), Eq. 8/9 (leg metrics), Eq. 10
# and the large-angle penalty (reward).
mutant eq6-ki-kd-swap common/pid_gains.h envs_test 'GainLawTest.*' \
  'g.kd * error_rate + g.ki * error_integral' 'g.ki * error_rate + g.kd * error_integral' \
  'Eq. 6: Ki and Kd swapped'
mutant eq6-rate-integral-swap envs/gain_law.h envs_test 'GainLawTest.*' \
  'PidLaw<Eigen::Vector3d>(g, error, error_rate, error_integral)' \
  'PidLaw<Eigen::Vector3d>(g, error, error_integral, error_rate)' \
  'Eq. 6: the error rate and integral passed in each other'"'"'s place'
mutant eq7-vector-plus-one envs/gain_law.h envs_test 'GainLawTest.*' \
  'return v * (limit / (v.norm() + limit));' 'return v * (limit / v.norm());' \
  'Eq. 7 (vector): the +1 dropped'
mutant eq7-per-axis-plus-one envs/gain_law.h envs_test 'GainLawTest.*' \
  'v.array() * (limit / (v.array().abs() + limit))' 'v.array() * (limit / v.array().abs())' \
  'Eq. 7 (per axis): the +1 dropped'
mutant eq7-per-axis-knee envs/gain_law.h envs_test 'GainLawTest.*' \
  '(v.array().abs() + limit)' '(v.array().abs() + 1.0)' \
  'Eq. 7 (per axis): the knee fixed at 1 m/s whatever the limit'
mutant eq8-distance envs/leg_metrics.cc envs_test 'LegMetricsTest.*' \
  'metrics_.distance_m = (target - start).norm();' \
  'metrics_.distance_m = (target - start).squaredNorm();' \
  'Eq. 8: squared distance'
mutant eq9-minus-50 envs/leg_metrics.cc envs_test 'LegMetricsTest.*' \
  'std::max(steps_ - settle_steps_, 1) * dt_' 'std::max(steps_, 1) * dt_' \
  'Eq. 9: Timestep - 50 without the - 50'
mutant settle-streak-reset envs/leg_metrics.cc envs_test 'LegMetricsTest.*' \
  'in_tolerance_streak_ + 1 : 0;' 'in_tolerance_streak_ + 1 : in_tolerance_streak_;' \
  'settling: leaving the tolerance does not restart the count'
mutant eq10-exp envs/reward.cc envs_test 'RewardTest.*' \
  'params.settle_scale * std::exp(s.effective_speed)' 'params.settle_scale * s.effective_speed' \
  'Eq. 10: exp dropped'
mutant tilt-limit-boundary envs/reward.cc envs_test 'RewardTest.*' \
  'if (s.max_tilt_deg > params.tilt_limit)' 'if (s.max_tilt_deg >= params.tilt_limit)' \
  'large-angle penalty already at exactly the tilt limit'

# The PX4-style cascade.
mutant vel-p-gain envs/control/velocity_control.cc control_test 'VelocityControlTest.*' \
  'vel_error.cwiseProduct(gain_p_) + integral_' 'vel_error.cwiseProduct(gain_i_) + integral_' \
  'velocity loop: the P term weighted by the I gain'
mutant vel-integral-dt envs/control/velocity_control.cc control_test 'VelocityControlTest.*' \
  'integral_ += vel_error.cwiseProduct(gain_i_) * dt;' \
  'integral_ += vel_error.cwiseProduct(gain_i_);' \
  'velocity loop: the integrator ignores dt'
mutant vel-antiwindup-sign envs/control/velocity_control.cc control_test 'VelocityControlTest.*' \
  '(thrust(2) >= -to_thrust.thrust_min() && vel_error(2) >= 0.0)' \
  '(thrust(2) >= -to_thrust.thrust_min() && vel_error(2) <= 0.0)' \
  'velocity loop: vertical anti-windup at minimum thrust freezes the wrong direction'
mutant vel-z-antiwindup-off envs/control/velocity_control.cc control_test 'VelocityControlTest.*' \
  'vel_error(2) = 0.0;' '(void)0;' \
  'velocity loop: the vertical integrator runs on into a thrust limit'
mutant vel-arw-sign envs/control/velocity_control.cc control_test 'VelocityControlTest.*' \
  'vel_error.head<2>() -= arw_gain * (acc_sp_xy - acc_limited_xy);' \
  'vel_error.head<2>() += arw_gain * (acc_sp_xy - acc_limited_xy);' \
  'velocity loop: the horizontal tracking anti-windup feeds the unproduced part back with the wrong sign'
mutant vel-arw-off envs/control/velocity_control.cc control_test 'VelocityControlTest.*' \
  'acc_sp_xy.squaredNorm() > acc_produced_xy.squaredNorm() ? acc_produced_xy : acc_sp_xy;' \
  'acc_sp_xy;' \
  'velocity loop: saturation never seen by the horizontal anti-windup'
mutant thrust-xy-margin envs/control/acceleration_to_thrust.cc control_test 'AccelerationToThrustTest.*' \
  'const double xy_allocated = std::min(xy_norm, thr_xy_margin_);' \
  'const double xy_allocated = 0.0;' \
  'thrust saturation: vertical takes everything, no horizontal margin (MPC_THR_XY_MARG)'
mutant pos-z-limits envs/control/position_control.cc control_test 'PositionControlTest.*' \
  '-vel_max_up_, vel_max_dn_)' '-vel_max_dn_, vel_max_up_)' \
  'position loop: up and down speed limits swapped (NED)'
mutant rate-saturation envs/control/rate_control.cc control_test 'RateControlTest.*' \
  'if (saturation_positive_[i]) e = std::min(e, 0.0);' \
  'if (saturation_positive_[i]) e = std::max(e, 0.0);' \
  'rate loop: a positively saturated axis integrates further into the saturation'
mutant rate-saturation-frozen envs/control/rate_control.cc control_test 'RateControlTest.*' \
  'if (saturation_positive_[i]) e = std::min(e, 0.0);' \
  'if (saturation_positive_[i]) e = 0.0;' \
  'rate loop: a positively saturated axis frozen both ways, so it cannot unwind'
mutant rate-saturation-neg-off envs/control/rate_control.cc control_test 'RateControlTest.*' \
  'if (saturation_negative_[i]) e = std::max(e, 0.0);' '(void)saturation_negative_;' \
  'rate loop: a negatively saturated axis integrates on into the saturation'
mutant cascade-saturation-lost envs/control/cascade.cc control_test 'CascadeTest.*' \
  'rate_.SetSaturation(allocation_.saturation_positive(), allocation_.saturation_negative());' \
  '(void)0;' \
  'cascade: the allocator'"'"'s saturation never reaches the rate loop (integrator never frozen)'
mutant cascade-saturation-swap envs/control/cascade.cc control_test 'CascadeTest.*' \
  'rate_.SetSaturation(allocation_.saturation_positive(), allocation_.saturation_negative());' \
  'rate_.SetSaturation(allocation_.saturation_negative(), allocation_.saturation_positive());' \
  'cascade: positive and negative saturation swapped on the way to the rate loop'
mutant alloc-achieved-unclipped envs/control/control_allocation.cc control_test \
  'ControlAllocationTest.*:CascadeTest.*' \
  'allocated_ = ControlFromMotors(motors_);' 'allocated_ = ControlFromMotors(u);' \
  'allocation: the achieved torque (and the saturation flags) from the command before the clip'
mutant alloc-flags-unclipped envs/control/control_allocation.cc control_test \
  'ControlAllocationTest.*:CascadeTest.*' \
  'const Eigen::Vector3d unallocated = c.head<3>() - allocated_.head<3>();' \
  'const Eigen::Vector3d unallocated = c.head<3>() - ControlFromMotors(u).head<3>();' \
  'allocation: the saturation flags from the command before the clip'
mutant att-yaw-weight envs/control/attitude_control.cc control_test 'AttitudeControlTest.*' \
  'gain_p_(2) /= yaw_weight_;' 'gain_p_(2) *= yaw_weight_;' \
  'attitude loop: the yaw gain scaled by the yaw weight instead of compensated'
mutant att-reduced-axis envs/control/attitude_control.cc control_test 'AttitudeControlTest.*' \
  'const double a = 1.0 + vz, b = -vy, c = vx;' 'const double a = 1.0 + vz, b = vy, c = vx;' \
  'attitude loop: the body-frame reduced rotation about the mirrored axis'
mutant att-yaw-short-way envs/control/attitude_control.cc control_test 'AttitudeControlTest.*' \
  'if (yaw_w < 0.0) yaw_w = -yaw_w, yaw_z = -yaw_z;' 'if (yaw_w < 0.0) yaw_w = -yaw_w;' \
  'attitude loop: the remaining yaw made canonical in one component only'
mutant limit-tilt-inside envs/control/acceleration_to_thrust.cc control_test 'LimitTiltTest.*' \
  'if (dot >= cos_max_angle) return body_unit;' 'if (dot <= cos_max_angle) return body_unit;' \
  'tilt limit: the thrust axis kept as it is beyond the limit instead of within it'

# PPO: clipping, advantage normalisation, GAE, the truncation bootstrap.
ppo='PpoLossTest.*:*PpoLossGradientTest.*:GaeTest.*:PpoTrainerTest.*'
mutant ppo-clip-min-max agents/ppo/ppo_loss.cc ppo_test "$ppo" \
  'policy_sum += static_cast<double>(std::min(unclipped, clipped_term));' \
  'policy_sum += static_cast<double>(std::max(unclipped, clipped_term));' \
  'clipped surrogate: max of the two terms instead of min'
mutant ppo-clip-gradient agents/ppo/ppo_loss.cc ppo_test "$ppo" \
  'dlogp(i) = unclipped <= clipped_term ?' 'dlogp(i) = unclipped >= clipped_term ?' \
  'clipped surrogate: the gradient flows where the clipped term is the smaller'
mutant adv-norm-mean agents/ppo/ppo_loss.cc ppo_test "$ppo" \
  'adv = (advantages.array() - mean) / (std::sqrt(var) + T(1e-8));' \
  'adv = advantages.array() / (std::sqrt(var) + T(1e-8));' \
  'advantage normalisation without subtracting the mean'
mutant adv-norm-unbiased agents/ppo/ppo_loss.cc ppo_test "$ppo" \
  '(advantages.array() - mean).square().sum() / T(n - 1)' \
  '(advantages.array() - mean).square().sum() / T(n)' \
  'advantage normalisation with the biased std (numpy'"'"'s, not torch'"'"'s)'
mutant gae-lambda agents/ppo/rollout_buffer.cc ppo_test "$ppo" \
  'last_gae = delta + gamma * gae_lambda * next_non_terminal * last_gae;' \
  'last_gae = delta + gamma * next_non_terminal * last_gae;' \
  'GAE: lambda dropped from the trace'
mutant gae-done-cut agents/ppo/rollout_buffer.cc ppo_test "$ppo" \
  'buffer.rewards(i) + gamma * next_value * next_non_terminal - buffer.values(i)' \
  'buffer.rewards(i) + gamma * next_value - buffer.values(i)' \
  'GAE: a done step still bootstraps from the next episode'"'"'s value'
mutant gae-last-value-env0 agents/ppo/rollout_buffer.cc ppo_test "$ppo" \
  'last_values(e) : buffer.values(i + n_envs)' 'last_values(0) : buffer.values(i + n_envs)' \
  'GAE: every env bootstraps its last step from env 0'"'"'s last value'
mutant gae-next-value-neighbour agents/ppo/rollout_buffer.cc ppo_test "$ppo" \
  'last_values(e) : buffer.values(i + n_envs)' 'last_values(e) : buffer.values(i + 1)' \
  'GAE: the next value taken from the neighbouring env'"'"'s column'
mutant gae-trace-across-envs agents/ppo/rollout_buffer.cc ppo_test "$ppo" \
  $'  for (int e = 0; e < n_envs; ++e) {\n    float last_gae = 0.0f;' \
  $'  float last_gae = 0.0f;\n  for (int e = 0; e < n_envs; ++e) {' \
  'GAE: the advantage trace carried from one env'"'"'s column into the next'
mutant bootstrap-gamma agents/ppo/rollout_buffer.h ppo_test "$ppo" \
  'reward + gamma * final_value : reward' 'reward + final_value : reward' \
  'truncation bootstrap without the discount'
mutant bootstrap-terminated agents/ppo/ppo_trainer.cc ppo_test "$ppo" \
  'if (truncated[i] && !terminated[i]) bootstrap_rows_' 'if (!terminated[i]) bootstrap_rows_' \
  'truncation bootstrap on every step that did not terminate'
mutant bootstrap-unnormalised agents/ppo/ppo_trainer.cc ppo_test "$ppo" \
  'NormalizeObservations(state_.observation_rms, finals, finals);' '(void)finals;' \
  'truncation bootstrap on the unnormalised final observation (normalize_observations = true)'

# Files: the read-back of every atomic write (the results commit's), the checkpoint's CRC-32 on
# the reads of a part (eval's policy, train --resume's stored config) and of the whole (resume,
# a training-store snapshot, Python's .curves).
mutant commit-readback-offset common/atomic_file.cc hdf5_test 'H5Test.*' \
  'std::memcmp(buffer.data(), bytes.data() + done, n)' 'std::memcmp(buffer.data(), bytes.data(), n)' \
  'results commit: every 1 MiB read-back buffer compared with the first MiB written'
mutant atomic-readback-offset common/atomic_file.cc common_test 'AtomicFileTest.*' \
  'std::memcmp(buffer.data(), bytes.data() + done, n)' 'std::memcmp(buffer.data(), bytes.data(), n)' \
  'atomic write: every 1 MiB read-back buffer compared with the first MiB written'
mutant ckpt-crc-partial-reads experiments/run/checkpoint.cc run_test 'CheckpointTest.*' \
  'if (stored != Crc32(' 'if (whole_file && stored != Crc32(' \
  'checkpoint: no CRC-32 check where only a part is read (eval'"'"'s policy, --resume'"'"'s config)'
mutant ckpt-crc-whole-reads experiments/run/checkpoint.cc run_test 'CheckpointTest.*' \
  'if (stored != Crc32(' 'if (!whole_file && stored != Crc32(' \
  'checkpoint: no CRC-32 check where the whole file is read (resume, snapshots, .curves)'

# The planner.
mutant margin-sqrt2 agents/planning/planner_params.cc planning_test 'PlannerParamsTest.*:PlannerTest.*' \
  'std::sqrt(3.0) / 2.0 * resolution' 'std::sqrt(2.0) / 2.0 * resolution' \
  'least safety margin sqrt(2)/2 cells instead of sqrt(3)/2'
mutant margin-boundary agents/planning/planner_params.cc planning_test 'PlannerParamsTest.*:PlannerTest.*' \
  'if (safety_margin < half_diagonal)' 'if (safety_margin <= half_diagonal)' \
  'a safety margin of exactly sqrt(3)/2 cells refused'
mutant astar-decrease-key agents/planning/grid_astar.cc planning_test '*GridAStarTest.*:*RandomGridTest.*' \
  'if (reached && ng >= old_g) continue;' 'if (reached && ng <= old_g) continue;' \
  'A*: a cheaper way to a queued cell ignored, a dearer one taken'
mutant astar-heuristic agents/planning/grid_astar.cc planning_test '*GridAStarTest.*:*RandomGridTest.*' \
  'c.axis2 * (b - d) + c.axis1 * (a - b)' 'c.axis2 * (b - d) + c.axis2 * (a - b)' \
  'A*: octile heuristic overestimates straight moves (inadmissible)'
mutant shortcut-next agents/planning/path_tools.cc planning_test 'PathToolsTest.*' \
  'SegmentFree(grid, path[anchor], path[next + 1])' 'SegmentFree(grid, path[anchor], path[next])' \
  'shortcutting checks the segment it already has, not the one it takes'
mutant inflation agents/planning/occupancy_grid.cc planning_test 'OccupancyGridTest.*:PlannerTest.*' \
  'SignedDistance(s, CellCenter({i, j, k})) <= inflation_' \
  'SignedDistance(s, CellCenter({i, j, k})) <= 0.0' \
  'obstacles not inflated by the drone radius and margin'

# The statistics of the report (mean and 95 % CI over seeds).
mutant sd-unbiased experiments/results/statistics.cc results_test 'StatisticsTest.*' \
  'std::sqrt(ss / (r.n - 1))' 'std::sqrt(ss / r.n)' \
  'CI: population instead of sample standard deviation'
mutant t-df experiments/results/statistics.cc results_test 'StatisticsTest.*' \
  'StudentTQuantile(0.975, r.n - 1)' 'StudentTQuantile(0.975, r.n)' \
  'CI: Student t with n instead of n - 1 degrees of freedom'
mutant ci-sqrt-n experiments/results/statistics.cc results_test 'StatisticsTest.*' \
  'sd / std::sqrt(static_cast<double>(r.n))' 'sd / static_cast<double>(r.n)' \
  'CI: standard error over n instead of sqrt(n)'
mutant t-bisection experiments/results/statistics.cc results_test 'StatisticsTest.*' \
  '(StudentTCdf(mid, df) < p ? lo : hi) = mid;' '(StudentTCdf(mid, df) > p ? lo : hi) = mid;' \
  't quantile: bisection moves the wrong end'

if ((list)); then
  for k in "${!ids[@]}"; do printf '%-24s %s: %s\n' "${ids[k]}" "${files[k]}" "${whats[k]}"; done
  exit 0
fi

# Which mutants run.
selected=()
if [[ -n "$only" ]]; then
  IFS=',' read -r -a wanted <<<"$only"
  for w in "${wanted[@]}"; do
    found=0
    for k in "${!ids[@]}"; do [[ "${ids[k]}" == "$w" ]] && { selected+=("$k"); found=1; }; done
    ((found)) || { echo "mutants.sh: --only: no mutant '$w' (--list shows them)" >&2; exit 2; }
  done
else
  selected=("${!ids[@]}")
fi

# Counts occurrences of argv[2] in file argv[1]; with argv[3], replaces the one occurrence.
edit() {
  /usr/bin/python3 - "$@" <<'EOF'
import sys
path, old = sys.argv[1], sys.argv[2]
text = open(path).read()
if len(sys.argv) == 3:
    print(text.count(old))
else:
    open(path, "w").write(text.replace(old, sys.argv[3], 1))
EOF
}

# Every original must occur exactly once in the working tree before anything is built.
for k in "${selected[@]}"; do
  if [[ ! -f "$repo/${files[k]}" ]]; then
    echo "mutants.sh: mutant ${ids[k]}: no such file ${files[k]}" >&2
    exit 2
  fi
  n="$(edit "$repo/${files[k]}" "${originals[k]}")"
  if [[ "$n" != 1 ]]; then
    echo "mutants.sh: mutant ${ids[k]}: its original text occurs $n times in ${files[k]} (exactly once needed): '${originals[k]}'" >&2
    exit 2
  fi
done
if ((check)); then
  echo "mutants: the original text of each of the ${#selected[@]} mutants occurs once"
  exit 0
fi

start_time=$SECONDS
work="$(mktemp -d "${TMPDIR:-/tmp}/airpilot-mutants.XXXXXX")"
trap 'rm -rf "$work"' EXIT
trap 'exit 130' INT TERM
src="$work/src"
mkdir -p "$src"
# The working tree as it is (tracked and untracked files, not the ignored build folders).
(cd "$repo" && git ls-files -z --cached --others --exclude-standard) |
  tar -C "$repo" --null -T - -cf - | tar -C "$src" -xf -

# ccache with the copy as its base dir: paths become relative, so the copy's objects hit the
# cache of a build of the checkout made with CCACHE_BASEDIR at or above the repo (the README's).
export CCACHE_BASEDIR="$src" CCACHE_NOHASHDIR=true
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
echo "mutants: configuring a copy of the tree in $src"
# The README's options (the Python package's PIC flags included), so that the objects match.
cmake -S "$src" -B "$src/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
  >"$work/cmake.log" 2>&1 ||
  { cat "$work/cmake.log" >&2; exit 1; }

mapfile -t needed < <(for k in "${selected[@]}"; do echo "${targets[k]}"; done | sort -u)
echo "mutants: building ${needed[*]} (nice -n 10)"
nice -n 10 ninja -C "$src/build" -j "$(nproc)" "${needed[@]}" >"$work/build.log" 2>&1 ||
  { tail -50 "$work/build.log" >&2; exit 1; }

# A mutant is caught only against tests that pass without it.
run_tests() {  # target filter log
  (cd "$src/build" && timeout 900 "bin/$1" --gtest_filter="$2" --gtest_brief=1) >"$3" 2>&1
}
mapfile -t pairs < <(for k in "${selected[@]}"; do echo "${targets[k]} ${filters[k]}"; done | sort -u)
for pair in "${pairs[@]}"; do
  read -r target filter <<<"$pair"
  if ! run_tests "$target" "$filter" "$work/baseline.log"; then
    echo "mutants: the unmutated tests fail: $target --gtest_filter='$filter'" >&2
    tail -30 "$work/baseline.log" >&2
    exit 1
  fi
  grep -q '^\[  PASSED  \] [1-9]' "$work/baseline.log" || { echo "mutants: no tests ran for $target $filter" >&2; exit 1; }
done
setup=$((SECONDS - start_time))
echo "mutants: the unmutated tests pass ($setup s to copy, build and check); ${#selected[@]} mutants"

results=() caught=0 survived=0 slowest="${selected[0]}" slowest_s=-1
for k in "${selected[@]}"; do
  id="${ids[k]}" file="$src/${files[k]}" t0=$SECONDS
  cp -p "$file" "$work/original"
  edit "$file" "${originals[k]}" "${replacements[k]}"
  if ! nice -n 10 ninja -C "$src/build" -j "$(nproc)" "${targets[k]}" >"$work/build.log" 2>&1; then
    cp "$work/original" "$file"
    echo "mutants: mutant $id does not compile (not a realistic mutant: fix the list)" >&2
    tail -20 "$work/build.log" >&2
    exit 2
  fi
  status=0
  run_tests "${targets[k]}" "${filters[k]}" "$work/test.log" || status=$?
  cp "$work/original" "$file"
  touch "$file"  # newer than the mutated object: the next build puts the original back
  if ((status == 0)); then
    verdict="survived" by="" survived=$((survived + 1))
  else
    caught=$((caught + 1)) verdict="caught"
    # --gtest_brief prints one FAILED line per failing test (and no summary list).
    failing="$(grep -c '^\[  FAILED  \] ' "$work/test.log" || true)"
    first="$(grep -m1 -o '^\[  FAILED  \] [A-Za-z][^ ,]*' "$work/test.log" | sed 's/^\[  FAILED  \] //' || true)"
    if ((status == 124)); then
      by="timed out (900 s)"
    elif [[ -n "$first" ]]; then
      by="$first"
      ((${failing:-1} > 1)) && by="$by and $((failing - 1)) more"
    else
      by="exit $status"
    fi
  fi
  took=$((SECONDS - t0))
  ((took > slowest_s)) && slowest="$k" slowest_s="$took"
  printf 'mutants: %-24s %-8s %4ds  %s\n' "$id" "$verdict" "$took" "$by"
  results+=("$k|$verdict|$by")
done
elapsed=$((SECONDS - start_time))

echo
echo "mutants: $caught of ${#selected[@]} caught, $survived survived ($((elapsed / 60)) min $((elapsed % 60)) s)"
for r in "${results[@]}"; do
  IFS='|' read -r k verdict by <<<"$r"
  [[ "$verdict" == survived ]] && echo "  survived: ${ids[k]} (${files[k]}: ${whats[k]})"
done

if [[ -z "$only" ]]; then
  md() { sed 's/|/\\|/g' <<<"$1" | sed ':a;N;$!ba;s/\n/\\n/g'; }  # a table cell, on one line
  commit="$(git -C "$repo" rev-parse --short HEAD)"
  [[ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]] && commit="$commit + uncommitted changes"
  block="$work/block.md"
  {
    echo "<!-- mutants:begin -->"
    echo "## Mutants"
    echo
    echo "\`bash scripts/mutants.sh\` (on demand, not in CI) copies the working tree to a temporary folder, builds"
    echo "the test binaries once (with ccache), then applies each mutant below alone, rebuilds that binary,"
    echo "runs the tests that mirror the mutated file and puts the file back; it prints a summary, exits 1"
    echo "if a mutant survives and rewrites this block. \`--only id,...\` reruns some (this block left alone),"
    echo "\`--list\` lists them, \`--check\` only checks that each original text is still in its file once."
    echo
    echo "Last run of \`bash scripts/mutants.sh\`: $(date -u '+%Y-%m-%d %H:%M UTC'), tree at $commit,"
    echo "$(nproc) cores, $((elapsed / 60)) min $((elapsed % 60)) s ($setup s of them to copy, build and run the unmutated tests;"
    echo "the slowest mutant, \`${ids[slowest]}\` in \`${files[slowest]}\`, $slowest_s s to rebuild and test: a header that"
    echo "many files include costs minutes, a \`.cc\` file seconds): **$caught of ${#selected[@]} mutants caught**, $survived survived."
    echo
    echo "| mutant | file | original → replacement | bug | tests run | result | failing tests |"
    echo "|---|---|---|---|---|---|---|"
    for r in "${results[@]}"; do
      IFS='|' read -r k verdict by <<<"$r"
      echo "| \`${ids[k]}\` | \`${files[k]}\` | \`$(md "${originals[k]}")\` → \`$(md "${replacements[k]}")\` | $(md "${whats[k]}") | \`${targets[k]}\` \`$(md "${filters[k]}")\` | $verdict | $(md "$by") |"
    done
    echo "<!-- mutants:end -->"
  } >"$block"
  doc="$repo/docs/reliability.md"
  if [[ -f "$doc" ]] && grep -q '^<!-- mutants:begin -->$' "$doc" && grep -q '^<!-- mutants:end -->$' "$doc"; then
    /usr/bin/python3 - "$doc" "$block" <<'EOF'
import sys
doc, block = sys.argv[1], open(sys.argv[2]).read()
text = open(doc).read()
head, rest = text.split("<!-- mutants:begin -->\n", 1)
_, tail = rest.split("<!-- mutants:end -->\n", 1)
open(doc + ".tmp", "w").write(head + block + tail)
EOF
    mv "$doc.tmp" "$doc"
    echo "mutants: wrote the table into docs/reliability.md"
  else
    echo "mutants: docs/reliability.md has no <!-- mutants:begin --> / <!-- mutants:end --> lines; the table is not written" >&2
    exit 1
  fi
fi
((survived == 0))
