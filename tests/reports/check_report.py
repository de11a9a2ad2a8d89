import json, re, sqlite3, statistics, sys
html, db = open(sys.argv[1]).read(), sqlite3.connect(sys.argv[2])
fail = []
table = html[html.index('<h2>KPIs per point'):html.index('</table>')]
header = re.findall(r'<th>([^<]*)</th>', table)
col = header.index('throughput_per_h')
rows = re.findall(r'<tr><td>.*?</tr>', table)
blank = [r for r in rows if re.findall(r'<td>([^<]*)</td>', r)[col] == '']
if len(rows) != 14 or blank:
    fail.append(f'throughput column: {len(rows)} rows, {len(blank)} blank')
start = html.index('const specs = ') + len('const specs = ')
specs = json.loads(html[start:html.index(';\n', start)])
def title(s):
    t = s.get('title')
    return t['text'] if isinstance(t, dict) else t
by_title = {title(s): s for s in specs.values()}
# Numeric order: 5, 10, 60 although the sweep lists 10, 5, 60.
freq = by_title['buffer: against frequency']
if freq['facet']['column']['sort'] != ['capacity 5', 'capacity 10', 'capacity 60']:
    fail.append('facet order ' + str(freq['facet']['column']['sort']))
cap = by_title['buffer: against capacity']
if cap['spec']['layer'][0]['encoding']['x']['sort'] != ['5', '10', '60']:
    fail.append('axis order ' + str(cap['spec']['layer'][0]['encoding']['x']['sort']))
# The paired difference of capacity 60 from the baseline 10 at 25 /min, from the stored runs.
def runs(capacity, frequency):
    q = """SELECT r.replication, k.value FROM kpis k JOIN runs r ON r.id = k.run_id
           JOIN scenarios s ON s.id = r.scenario_id WHERE s.study = 'buffer'
           AND k.name = 'good_per_h' AND s.swept_values LIKE ? AND s.swept_values LIKE ?"""
    return dict(db.execute(q, (f'%"component.pots.capacity":"{capacity}"%',
                               f'%"component.workcell.frequency":"{frequency}"%')).fetchall())
a, b = runs(60, '25 /min'), runs(10, '25 /min')
d = [a[r] - b[r] for r in sorted(a) if r in b]
diff = by_title.get('buffer: good_per_h against capacity 10')
if diff is None or len(d) != 3:
    fail.append(f'no differences chart, or {len(d)} pairs')
else:
    row = [r for r in diff['data']['values']
           if r['x'] == '60' and r['others'] == 'frequency 25 /min']
    if len(row) != 1 or abs(row[0]['mean'] - statistics.mean(d)) > 1e-9 or row[0]['pairs'] != 3:
        fail.append(f'difference {row} against {statistics.mean(d)}')
if 'distinguishable from it:' not in html:
    fail.append('no verdict sentence')
if fail:
    print('FAIL:', '; '.join(fail))
    sys.exit(1)
