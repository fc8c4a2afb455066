#!/usr/bin/python3
"""Instructions per simulated second of the host AI in a two-AI skuba-match (callgrind).

    bench/host_ai/match_ai_cost.py [--bin build/native/bin/skuba-match] [--half-s 20] [--seed 3]
    bench/host_ai/match_ai_cost.py --profile callgrind.out.PID --simulated-s 53.6  # an existing profile

Runs the match under valgrind --tool=callgrind (all of it is collected), then sums the
inclusive cost of the AI's entry points: TeamAI::compute and TeamAI::flush (the 60 Hz
frame: strategy, control, radio, debug; in skuba-match also the vision filter and the model
estimators, taken in at the frame's start) and the TeamAI bus handlers (vision, referee,
radio feedback). Instruction counts do not depend on the
machine's load, unlike wall-clock time (docs/performance.md, "The host AI in a match").
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

PARTS = [
    ('ControlModule::step', r'^skuba::ai::ControlModule::step\('),
    ('  SubGoalPlanner::plan', r'^skuba::ai::SubGoalPlanner::plan\('),
    ('  ErrtPlanner::plan', r'^skuba::ai::ErrtPlanner::plan\(.*int\)$'),
    ('  ObstacleMap::nearest_free_point', r'^skuba::ai::ObstacleMap::nearest_free_point\('),
    ('  trajectory_2d', r'^skuba::ai::trajectory_2d\('),
    ('LatencyEstimator::note_detection', r'^skuba::ai::LatencyEstimator::note_detection\('),
    ('VisionModule::add_detection', r'^skuba::ai::VisionModule::add_detection\('),
    ('VisionModule::estimate', r'^skuba::ai::VisionModule::estimate\('),
    ('StrategyModule::step', r'^skuba::ai::StrategyModule::step\('),
]
FRAME = r'^skuba::ai::TeamAI::(compute\(double\)|flush\(\))$'  # TeamAI::frame calls both
HANDLERS = (r'^std::_Function_handler<void \(skuba::(vision_detection_t|referee_t|radio_frame_t) const&\), '
            r'skuba::ai::TeamAI::TeamAI\(.*\{lambda.*_M_invoke')


def inclusive_costs(profile):
    # Run from outside the source tree: there callgrind_annotate finds the sources by
    # their relative names and splits a function's cost between the two spellings.
    out = subprocess.run(['callgrind_annotate', '--inclusive=yes', '--threshold=100', '--auto=no',
                          os.path.abspath(profile)], capture_output=True, text=True, check=True, cwd='/').stdout
    costs = {}
    for line in out.splitlines():
        # Function lines end with the object in brackets; inlined parts attributed to other
        # files repeat the name without it.
        m = re.match(r'\s*([\d,]+) \([ \d.]+%\)\s+(\S.*)$', line)
        if not m or not line.rstrip().endswith(']'):
            continue
        name = re.sub(r' \[[^\]]*\]$', '', m.group(2))
        fn = name.split(':', 1)[1] if ':' in name.split('(')[0] else name
        costs[fn] = max(costs.get(fn, 0), int(m.group(1).replace(',', '')))
    return costs


def pick(costs, pattern, lambdas=False):
    return sum(v for k, v in costs.items() if re.search(pattern, k) and (lambdas or '{lambda' not in k))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--bin', default='build/native/bin/skuba-match')
    ap.add_argument('--half-s', type=float, default=20)
    ap.add_argument('--seed', type=int, default=3)
    ap.add_argument('--profile', help='an existing callgrind output of such a match')
    ap.add_argument('--simulated-s', type=float, help='with --profile: the match\'s simulated seconds')
    a = ap.parse_args()
    if a.profile:
        if not a.simulated_s:
            sys.exit('--profile needs --simulated-s')
        profile, sim_s = a.profile, a.simulated_s
    else:
        tmp = tempfile.mkdtemp(prefix='match_ai_cost.')
        profile = os.path.join(tmp, 'callgrind.out')
        summary = os.path.join(tmp, 'summary.json')
        cmd = ['valgrind', '--tool=callgrind', '--callgrind-out-file=' + profile, a.bin, '--blue', '6',
               '--yellow', '6', '--ai', 'blue', '--ai', 'yellow', '--half-s', str(a.half_s), '--half-time-s', '5',
               '--seed', str(a.seed), '--summary', summary]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(summary) as f:
            sim_s = json.load(f)['simulated_s']
        print(f'profile: {profile}')
    costs = inclusive_costs(profile)
    total = pick(costs, r'^skuba::match::Match::run\(')
    frame = pick(costs, FRAME)
    handlers = pick(costs, HANDLERS, lambdas=True)
    ai = frame + handlers
    print(f'simulated: {sim_s:.1f} s')
    print(f'match: {total / sim_s / 1e6:.1f} M instructions per simulated second')
    print(f'AI: {ai / sim_s / 1e6:.1f} M (frame {frame / sim_s / 1e6:.1f} M, handlers {handlers / sim_s / 1e6:.1f} M)')
    # With --threads 2 the two teams' TeamAI::compute run side by side (docs/performance.md,
    # "The AIs side by side"); the rest of the match is the simulator's share and serial.
    compute = pick(costs, r'^skuba::ai::TeamAI::compute\(double\)$')
    print(f'in the AIs\' parallel region (TeamAI::compute): {compute / sim_s / 1e6:.1f} M; '
          f'the rest of the match {(total - compute) / sim_s / 1e6:.1f} M')
    for label, pattern in PARTS:
        print(f'  {label:36s} {pick(costs, pattern) / sim_s / 1e6:7.1f} M')


if __name__ == '__main__':
    main()
