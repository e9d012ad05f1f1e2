"""Usage: python3 scripts/heights-street.py BPPT_BINARY LINES_PER_CITY

Street maps with seeded random building heights (issue 28's target): for each of N lines
of each city's .scen, import the line's map, give every obstacle rectangle a height drawn
uniformly in [5, 60] m by random.Random(line number) (Python's Mersenne Twister), plan with
the default multirotor and a band of 30 to 120 m, and compare the flight time with the plan
round every building (the plan's own height.around_flight_time_s, or its time when it stays flat)."""
import json, random, statistics, subprocess, sys
B = sys.argv[1]
N = int(sys.argv[2])
import os, tempfile
D = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'shared', 'data', 'movingai-street')
MAP = os.path.join(tempfile.mkdtemp(), 'street.json')
for city in ['Berlin_1_256', 'Boston_2_256', 'Paris_0_256']:
    lines = sum(1 for _ in open(f'{D}/{city}.map.scen')) - 1
    picks = [2 + (i * (lines - 1)) // N for i in range(N)]
    ratios, climbs, found, certified_3d = [], 0, 0, 0
    clean, xt, vt, roof = 0, 0.0, 0.0, float('inf')
    for ln in picks:
        out = subprocess.run([B, 'import', f'{D}/{city}.map', '--scen', f'{D}/{city}.map.scen', '--line', str(ln), '-o', MAP], capture_output=True, text=True)
        if out.returncode:
            print('import failed', city, ln, out.stderr.strip()); continue
        m = json.load(open(MAP))
        rng = random.Random(ln)
        for o in m['obstacles']:
            o['height'] = round(rng.uniform(5, 60), 2)
        json.dump(m, open(MAP, 'w'))
        r = subprocess.run([B, 'plan', MAP, '--min-altitude', '30', '--max-altitude', '120', '--fly', '--model', 'eq8', '--json'], capture_output=True, text=True)
        if r.returncode:
            print('plan failed', city, ln, r.stderr.strip()[:200]); continue
        p = json.loads(r.stdout)
        if p['status'] != 'found':
            print(city, ln, p['status']); continue
        found += 1
        f = p['flight']
        clean += f['collision_free'] and f['reached_goal']
        xt = max(xt, f['max_cross_track'])
        v = f.get('vertical')
        if v:
            vt = max(vt, v.get('max_height_error', 0.0)); roof = min(roof, v.get('least_height_above_roofs') or float('inf'))
        t = p['stats']['flight_time_s']
        h = p.get('height')
        if h:
            climbs += 1
            around = h.get('around_flight_time_s')
            ratios.append(t / around if around else float('nan'))
        else:
            ratios.append(1.0)
    good = [x for x in ratios if x == x]
    print(f"{city}: {found}/{len(picks)} found; climbs in {climbs}; flight time / around: median {statistics.median(good):.4f}, "
          f"least {min(good):.4f}, most {max(good):.4f}; climbing plans' median {statistics.median([x for x in good if x < 1] or [1]):.4f}; flights clean {clean}/{found}, cross-track <= {xt:.3f} m, vertical <= {vt:.3f} m, least above roofs {roof:.3f} m")
