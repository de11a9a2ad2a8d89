"""Checks a replay drawn in headless Chromium against the trace it carries.

Usage: check_animation.py PAGE.html DOM_AT_T1.html T1 DOM_AT_T2.html T2 DOM_PLAYED.html

At each chosen time, the position of every item riding a belt and of every moving gantry or
arm, as the DOM draws it, must be within a pixel of the position the trace implies (worked out
here from the records, apart from the page's script), and every machine's colour must be the
state the trace gives it then. The played page's clock must have advanced. Prints PASS.
"""
import html
import json
import re
import sys


def data_of(page):
    m = re.search(r'<script type="application/json" id="data">(.*?)</script>', page, re.S)
    return json.loads(m.group(1))


def index(data):
    by = {}
    for s, e, r, a, item in data["records"]:
        by.setdefault(data["names"][r], []).append((s, e, data["activities"][a], item))
    for l in by.values():
        l.sort(key=lambda x: x[0])
    return by


def state_at(by, who, t):
    last = None
    for s, e, act, _ in by.get(who, []):
        if act.startswith("state ") and s <= t:
            last = act[6:]
    return last


def mover_at(box, by, who, t):
    """Linear along each move, at the last place between moves."""
    keys = []
    for s, e, act, _ in by.get(who, []):
        op = box["ops"].get(act)
        if op and op.get("move"):
            a, b = box["places"][op["move"][0]], box["places"][op["move"][1]]
            keys.append((s, e, a, b))
    last = None
    for k in keys:
        if k[0] <= t:
            last = k
    if last is None:
        return (keys[0][2]["x"], keys[0][2]["y"]) if keys else None
    s, e, a, b = last
    if t >= e or e <= s:
        return (b["x"], b["y"])
    f = (t - s) / (e - s)
    return (a["x"] + f * (b["x"] - a["x"]), a["y"] + f * (b["y"] - a["y"]))


def circles(dom, cls, key):
    out = {}
    for m in re.finditer(r'<circle ([^>]*class="%s"[^>]*)>' % cls, dom):
        attrs = dict(re.findall(r'([\w-]+)="([^"]*)"', m.group(1)))
        out.setdefault(html.unescape(attrs[key]), []).append(attrs)
    return out


def check(page, dom, t):
    data = data_of(page)
    by = index(data)
    fails = []
    checked = {"items": 0, "movers": 0, "machines": 0}
    if 'data-errors=' in dom:
        fails.append("errors: " + re.search(r'data-errors="([^"]*)"', dom).group(1))
    drawn_items = circles(dom, "item", "data-item")
    drawn_movers = circles(dom, "mover", "data-resource")
    for box in data["boxes"]:
        if box["kind"] == "conveyor":
            for s, e, act, item in by.get(box["name"], []):
                if act != "ride" or not (s <= t <= e) or e <= s:
                    continue
                x = box["x"] + (t - s) / (e - s) * box["w"]
                got = drawn_items.get(str(item))
                if not got or min(abs(float(c["cx"]) - x) for c in got) > 1:
                    fails.append("item %s on %s: drawn %s, trace says x = %.2f" % (
                        item, box["name"], got and [c["cx"] for c in got], x))
                checked["items"] += 1
        for res in box.get("resources", []):
            if not res["mover"]:
                continue
            want = mover_at(box, by, res["name"], t)
            got = drawn_movers.get(res["name"])
            if want is None:
                continue
            if not got or abs(float(got[0]["cx"]) - want[0]) > 1 or abs(float(got[0]["cy"]) - want[1]) > 1:
                fails.append("%s: drawn at %s, trace says %s" % (
                    res["name"], got and (got[0]["cx"], got[0]["cy"]), want))
            state = state_at(by, res["name"], t)
            if got and state and got[0].get("fill") != data["colours"][state]:
                fails.append("%s: fill %s, but it is %s" % (res["name"], got[0].get("fill"), state))
            checked["movers"] += 1
    for m in re.finditer(r'<rect ([^>]*class="machine"[^>]*)>', dom):
        attrs = dict(re.findall(r'([\w-]+)="([^"]*)"', m.group(1)))
        who = html.unescape(attrs["data-resource"])
        state = state_at(by, who, t)
        if state and attrs.get("fill") != data["colours"][state]:
            fails.append("%s: fill %s, but it is %s" % (who, attrs.get("fill"), state))
        checked["machines"] += 1
    return fails, checked


def main():
    page = open(sys.argv[1]).read()
    fails = []
    for dom_file, t in ((sys.argv[2], float(sys.argv[3])), (sys.argv[4], float(sys.argv[5]))):
        dom = open(dom_file).read()
        m = re.search(r'data-time="([^"]*)"', dom)
        if not m or abs(float(m.group(1)) - t) > 1e-9:
            fails.append("the page at #t=%s shows %s" % (t, m and m.group(1)))
        f, checked = check(page, dom, t)
        fails += ["t = %s: %s" % (t, x) for x in f]
        print("t = %s: %d items, %d movers, %d machines checked" % (
            t, checked["items"], checked["movers"], checked["machines"]))
        if checked["items"] == 0 or checked["movers"] == 0 or checked["machines"] == 0:
            fails.append("t = %s: nothing of some kind to check (%s)" % (t, checked))
    played = open(sys.argv[6]).read()
    m = re.search(r'data-time="([^"]*)"', played)
    data = data_of(page)
    if not m or not float(m.group(1)) > data["from"]:
        fails.append("play did not advance the clock: %s" % (m and m.group(1)))
    elif 'data-errors=' in played:
        fails.append("errors while playing")
    else:
        print("played to %s s" % m.group(1))
    # No request can leave the page: nothing names a source elsewhere.
    if re.search(r'(src|href)=["\'](https?:)?//', page):
        fails.append("the page refers to something outside it")
    for f in fails:
        print("FAIL:", f)
    if not fails:
        print("PASS")
    sys.exit(1 if fails else 0)


main()
