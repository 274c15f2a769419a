#!/usr/bin/env python3
"""Bad-input fuzzing of flexdyn: mutate the shipped decks and scenarios, run the commands, and
flag what the project's rules forbid (README, "Bad input gets a clear error").

  tools/fuzz/fuzz_inputs.py [--flexdyn build/bin/flexdyn] [--seed 1] [--count 200] [--work DIR]

Each case mutates one or two fields (numbers to 0, negative, huge, NaN; strings and arrays to
odd values; duplicated, deleted or truncated lines), runs `flexdyn modes` or `transient` (decks)
or `flexdyn simulate` (scenarios), and reports:
  CRASH   a signal or an exit code other than 0, 1, 2 (or "terminate called", "Assertion")
  LEFT    a failed run that left its output file behind (a results file that a failed or
          interrupted simulation keeps, marked status = "failed", is not one)
  VAGUE   a failed run whose message names no file
  NAN     a successful run that printed nan
A clean run ends with "0 problems". Refused inputs and every case with a problem are kept in
--work for reading.
"""
import argparse, os, random, re, shutil, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NUMBERS = ['0.', '-1.', '1.E-30', '1.E30', '-0.', '1.E-300', '1.E300', '0.5', '-5.E3']
TOML_NUMBERS = ['0', '0.0', '-1.0', '1e300', '-1e300', 'nan', 'inf', '-inf', '1e-300', '-0.0']
TOML_OTHER = ['""', '"x"', '[]', '[0]', '[[0.0,0.0,0.0]]', 'true', '{}', '"step:1"',
              '"triangle:0:0"', '"half-sine:1:-1"', '"csv:nofile.csv"', '"step:nan"',
              '[1e300,0,0]', '[0,0,0]', '"all"', '[99999]', '[-1]']
NUM = re.compile(r'[-+]?\d*\.\d*([EeDd][-+]?\d+)?')


def kept_partial(flexdyn, path):
    """Whether `path` is a results file whose run failed and kept what it had (flexdyn's own
    reader says so: no h5py needed)."""
    r = subprocess.run([flexdyn, 'peaks', path], capture_output=True, text=True, timeout=60)
    return r.returncode == 0 and ': status failed' in r.stderr


def run(cmd, cwd, out):
    """The problems of one run (a list, empty when clean) and its exit code."""
    if os.path.exists(out):
        os.remove(out)
    try:
        r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return ['TIMEOUT'], -1
    problems = []
    aborted = 'terminate called' in r.stderr or 'Assertion' in r.stderr
    if r.returncode < 0 or r.returncode > 2 or aborted:
        problems.append('CRASH rc=%d %s' % (r.returncode, r.stderr.strip()[-300:]))
    elif r.returncode != 0:
        if os.path.exists(out) and not kept_partial(cmd[0], out):
            problems.append('LEFT ' + out)
        if not re.search(r'\.(bdf|toml|h5|csv)\b', r.stderr) and r.returncode == 1:
            problems.append('VAGUE ' + r.stderr.strip()[-200:])
    elif re.search(r'(?<![\w:])[-+]?nan\b', r.stdout.lower()):  # a number, not 'step:nan'
        problems.append('NAN in the output')
    if os.path.exists(out):
        os.remove(out)
    return problems, r.returncode


def mutate_deck(lines, rng):
    cards = [i for i, l in enumerate(lines) if l and l[0] != '$' and NUM.search(l)]
    for _ in range(rng.randint(1, 2)):
        i = rng.choice(cards)
        op = rng.random()
        if op < 0.7 and ',' in lines[i]:
            f = lines[i].split(',')
            js = [j for j, x in enumerate(f) if x.strip() and NUM.fullmatch(x.strip())]
            if js:
                f[rng.choice(js)] = rng.choice(NUMBERS)
            lines[i] = ','.join(f)
        elif op < 0.8:
            lines.insert(i, lines[i])
        elif op < 0.9:
            del lines[i]
            cards = [c - (c > i) for c in cards if c != i]
        else:
            k = rng.randrange(len(lines[i]) + 1)
            lines[i] = lines[i][:k]
    return lines


def mutate_toml(lines, rng):
    for _ in range(rng.randint(1, 2)):
        keys = [i for i, l in enumerate(lines) if '=' in l and not l.lstrip().startswith('#')]
        i = rng.choice(keys)
        k, v = lines[i].split('=', 1)
        op = rng.random()
        numbers = list(re.finditer(r'-?\d+(\.\d*)?([eE][-+]?\d+)?', v))
        if op < 0.6 and numbers:
            m = rng.choice(numbers)
            v = v[:m.start()] + rng.choice(TOML_NUMBERS) + v[m.end():]
        elif op < 0.85:
            v = ' ' + rng.choice(TOML_OTHER + TOML_NUMBERS)
        elif op < 0.93:
            del lines[i]
            continue
        else:
            lines.insert(i, lines[i])
            continue
        lines[i] = k + '=' + v
    return lines


def setup(flexdyn, work):
    """The databases the shipped scenarios name, built next to copies of the scenarios."""
    decks, scen = os.path.join(ROOT, 'data', 'decks'), os.path.join(ROOT, 'data', 'scenarios')
    for f in ['fig14_free_beam_shear.toml', 'fig18_t_beam.toml', 'table3_simulate.toml',
              'station_docking.toml']:
        shutil.copy(os.path.join(scen, f), work)
    steps = [
        ['modes', os.path.join(decks, 'table1_table3_cantilever.bdf'), '--out',
         'table1_table3_cantilever.h5', '--component', 'cantilever', '--nmodes', '10',
         '--interface', '1', '--normalize', 'grid:41,2'],
        ['modes', os.path.join(decks, 'fig14_cantilever_half.bdf'), '--out',
         'fig14_cantilever_half.h5', '--component', 'half', '--nmodes', '10', '--interface', '1'],
        ['mesh', 't-beam', '--part', 'centre', '--out', 't_beam_centre_3d.bdf'],
        ['modes', 't_beam_centre_3d.bdf', '--out', 't_beam.h5', '--component', 'centre',
         '--nmodes', '16'],
        ['modes', os.path.join(decks, 't_beam_appendage.bdf'), '--out', 't_beam.h5',
         '--component', 'appendage', '--nmodes', '4', '--interface', '100'],
        ['mesh', 'station', '--out', 'decks'],
        ['modes', 'decks/core.bdf', '--out', 'station.h5', '--component', 'core', '--nmodes', '50'],
        ['modes', 'decks/array.bdf', '--out', 'station.h5', '--component', 'array', '--nmodes',
         '17', '--interface', '1000'],
        ['modes', 'decks/module.bdf', '--out', 'station.h5', '--component', 'module', '--nmodes',
         '2', '--interface', '2000'],
    ]
    for s in steps:
        subprocess.run([flexdyn] + s + (['--quiet'] if s[0] == 'modes' else []), cwd=work,
                       check=True, capture_output=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--flexdyn', default=os.path.join(ROOT, 'build', 'bin', 'flexdyn'))
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--count', type=int, default=200, help='cases (half decks, half scenarios)')
    ap.add_argument('--work', default=os.path.join(ROOT, 'out', 'fuzz'))
    a = ap.parse_args()
    flexdyn = os.path.abspath(a.flexdyn)
    if os.path.exists(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    setup(flexdyn, a.work)
    rng = random.Random(a.seed)
    decks = sorted(os.path.join(ROOT, 'data', 'decks', f)
                   for f in os.listdir(os.path.join(ROOT, 'data', 'decks'))
                   if f.endswith('.bdf') and 'large' not in f)
    scenarios = sorted(os.path.join(a.work, f) for f in os.listdir(a.work) if f.endswith('.toml'))
    problems, ok = 0, 0
    for n in range(a.count):
        if n % 2 == 0:
            src = rng.choice(decks)
            text = '\n'.join(mutate_deck(open(src).read().split('\n'), rng))
            case = os.path.join(a.work, 'case%d.bdf' % n)
            cmd = rng.choice([['modes', case, '--nmodes', '4', '--component', 'c'],
                              ['transient', case, '--load', '2,2,step:1', '--dt', '1e-3',
                               '--duration', '0.02', '-q']])
        else:
            src = rng.choice(scenarios)
            text = '\n'.join(mutate_toml(open(src).read().split('\n'), rng))
            case = os.path.join(a.work, 'case%d.toml' % n)
            cmd = ['simulate', case, '-q']
        open(case, 'w').write(text)
        out = os.path.join(a.work, 'case%d.h5' % n)
        found, rc = run([flexdyn] + cmd + ['--out', out], a.work, out)
        for p in found:
            print('%s: %s: %s' % (os.path.basename(case), ' '.join(cmd[:1]), p))
        problems += len(found)
        if rc == 0:
            ok += 1
            if not found:
                os.remove(case)
    print('%d cases (%d ran, %d refused): %d problems' % (a.count, ok, a.count - ok, problems))
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
