// cropline's replay: draws the line at a simulated time from the trace the page carries.
// Everything is drawn from the trace's events alone: an item rides a belt linearly from the
// time it got on to the time it reached the end; a gantry or arm moves linearly between the
// places of a move from its start to its end and stays at the last place between moves; a
// machine has the state of its last state change; a buffer the level of its last change.
//
// cropReplay(root, data, hash) builds one replay inside `root` (the replay page has one, the
// report one beside each study's Gantt chart); with `hash`, the address's #t=SECONDS shows
// that moment and #play&speed=N plays.
window.cropReplay = (function () {
  "use strict";
  const errors = [];
  const report = (msg) => {
    errors.push(msg);
    document.body.dataset.errors = errors.join(" | ");
  };
  window.addEventListener("error", (e) => report(String(e.message)));
  document.addEventListener("securitypolicyviolation", (e) =>
    report("blocked request: " + e.blockedURI));
  let instances = 0;

  return function (root, data, hashControl) {
    const id = ++instances;
    root.innerHTML =
      '<div class="controls"><button class="play" type="button">play</button>' +
      '<label>speed <select class="speed"><option value="1">1x</option><option value="10">10x</option>' +
      '<option value="100">100x</option><option value="1000">1000x</option></select></label>' +
      '<input class="scrub" type="range" min="0" max="1000" step="1" value="0" aria-label="simulated time">' +
      '<span class="clock">0.000 s</span></div><div class="counters"></div>' +
      '<svg class="line" xmlns="http://www.w3.org/2000/svg"></svg><div class="legend"></div>';
    const NS = "http://www.w3.org/2000/svg";
    const svg = root.querySelector(".line");
    svg.setAttribute("width", data.width);
    svg.setAttribute("height", data.height);
    svg.setAttribute("viewBox", "0 0 " + data.width + " " + data.height);

    const el = (name, attrs, parent) => {
      const e = document.createElementNS(NS, name);
      for (const k in attrs) e.setAttribute(k, attrs[k]);
      (parent || svg).appendChild(e);
      return e;
    };

    // The records by resource and kind, each list in time order.
    const byResource = new Map();
    const list = (key) => {
      if (!byResource.has(key)) byResource.set(key, []);
      return byResource.get(key);
    };
    for (const r of data.records) {
      const who = data.names[r[2]];
      const act = data.activities[r[3]];
      list(who + "\u0000" + (act.startsWith("state ") ? "state" : act.startsWith("failed: ")
        ? "failed" : act === "level" || act === "out" || act === "ride" || act === "wait at end"
        ? act : "op")).push({ s: r[0], e: r[1], act: act, item: r[4] });
    }
    for (const l of byResource.values()) l.sort((a, b) => a.s - b.s);
    const records = (who, kind) => byResource.get(who + "\u0000" + kind) || [];
    // The last record starting at or before t.
    const lastAt = (l, t) => {
      let lo = 0, hi = l.length;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (l[mid].s <= t) lo = mid + 1; else hi = mid;
      }
      return lo > 0 ? l[lo - 1] : null;
    };
    const countTo = (l, t) => {
      let lo = 0, hi = l.length;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (l[mid].s <= t) lo = mid + 1; else hi = mid;
      }
      return lo;
    };
    const stateAt = (who, t) => {
      const r = lastAt(records(who, "state"), t);
      return r ? r.act.slice(6) : null;
    };
    const colour = (state) => (state && data.colours[state]) || "#ffffff";

    // The drawing.
    el("defs", {}).innerHTML = '<marker id="arrow' + id + '" viewBox="0 0 10 10" refX="10" refY="5" ' +
      'markerWidth="6" markerHeight="6" orient="auto"><path d="M0,0L10,5L0,10z" fill="#aaa"/></marker>';
    for (const [a, b] of data.links) {
      const p = data.boxes[a], q = data.boxes[b];
      const x1 = p.x + p.w, y1 = p.y + p.h / 2, x2 = q.x, y2 = q.y + q.h / 2;
      const back = x2 <= x1;
      const d = back
        ? "M" + (p.x + p.w / 2) + "," + (p.y + p.h) + " C" + (p.x + p.w / 2) + "," + (p.y + p.h + 60) +
          " " + (q.x + q.w / 2) + "," + (q.y + q.h + 60) + " " + (q.x + q.w / 2) + "," + (q.y + q.h)
        : "M" + x1 + "," + y1 + " C" + (x1 + 30) + "," + y1 + " " + (x2 - 30) + "," + y2 + " " + x2 + "," + y2;
      el("path", { class: "link", d: d, "marker-end": "url(#arrow" + id + ")" });
    }
    const dyn = [];  // what changes with time: functions of t
    for (const b of data.boxes) {
      const g = el("g", { "data-component": b.name });
      el("text", { x: b.x, y: b.y - 4 }, g).textContent = b.name;
      if (b.kind === "conveyor") {
        el("rect", { class: "belt", x: b.x, y: b.y, width: b.w, height: b.h }, g);
        const layer = el("g", {}, g);
        const rides = records(b.name, "ride"), waits = records(b.name, "wait at end");
        const r = Math.min(b.h / 2 - 2, Math.max(2, b.w / Math.max(1, b.capacity || 1) / 2 - 1));
        dyn.push((t) => {
          layer.textContent = "";
          for (const x of rides) {
            if (x.s > t) break;
            if (x.e < t) continue;
            const f = x.e > x.s ? (t - x.s) / (x.e - x.s) : 1;
            el("circle", { class: "item", "data-item": x.item, cx: b.x + f * b.w, cy: b.y + b.h / 2, r: r }, layer);
          }
          let k = 0;
          for (const x of waits) {
            if (x.s > t) break;
            if (x.e <= t) continue;
            el("circle", { class: "item", "data-item": x.item, cx: b.x + b.w - k * b.w / Math.max(1, b.capacity || 1),
              cy: b.y + b.h / 2, r: r }, layer);
            ++k;
          }
        });
      } else if (b.kind === "buffer") {
        el("rect", { class: "bin", x: b.x, y: b.y, width: b.w, height: b.h }, g);
        const fill = el("rect", { class: "level", x: b.x + 1, width: b.w - 2 }, g);
        const label = el("text", { x: b.x + 4, y: b.y + b.h - 4, "data-level": "" }, g);
        const levels = records(b.name, "level");
        dyn.push((t) => {
          const r = lastAt(levels, t);
          const n = r ? r.item : 0;
          const share = b.capacity ? Math.min(1, n / b.capacity) : Math.min(1, n / 20);
          fill.setAttribute("y", b.y + b.h - 1 - share * (b.h - 2));
          fill.setAttribute("height", share * (b.h - 2));
          label.textContent = n + (b.capacity ? " / " + b.capacity : "");
          label.setAttribute("data-level", n);
        });
      } else if (b.places) {
        el("rect", { class: "cell", x: b.x, y: b.y, width: b.w, height: b.h, rx: 6 }, g);
        // Places seen from above: those above one another share a dot and a label, named where
        // there are few enough to read.
        const spots = new Map();
        for (const p of b.places) {
          const key = Math.round(p.x) + "," + Math.round(p.y);
          if (!spots.has(key)) spots.set(key, { x: p.x, y: p.y, names: [] });
          spots.get(key).names.push(p.name);
        }
        for (const p of spots.values()) {
          el("circle", { class: "place", cx: p.x, cy: p.y, r: 2.5 }, g);
          if (spots.size <= 12) {
            el("text", { class: "place-name", x: p.x + 4, y: p.y + 12 }, g).textContent = p.names.join(", ");
          }
        }
        let row = 0;
        for (const res of b.resources) {
          const ops = records(res.name, "op"), fails = records(res.name, "failed");
          // Where a moving resource is: linear along its moves, at the last place between them.
          const keys = [];
          for (const o of ops) {
            const m = b.ops[o.act] && b.ops[o.act].move;
            if (m) keys.push({ s: o.s, e: o.e, a: b.places[m[0]], b: b.places[m[1]] });
          }
          const at = (t) => {
            const k = lastAt(keys, t);
            if (!k) return keys.length ? keys[0].a : (res.home !== null ? b.places[res.home] : null);
            if (t >= k.e || k.e <= k.s) return k.b;
            const f = (t - k.s) / (k.e - k.s);
            return { x: k.a.x + f * (k.b.x - k.a.x), y: k.a.y + f * (k.b.y - k.a.y) };
          };
          // What it holds: items taken as its taking operations start, handed on as its
          // delivering ones end.
          const held = [];
          for (const o of ops) {
            const info = b.ops[o.act];
            if (!info) continue;
            if (info.takes) held.push({ s: o.s, d: info.takes });
            if (info.delivers) held.push({ s: o.e, d: -info.delivers });
          }
          held.sort((x, y) => x.s - y.s);
          const holding = (t) => {
            let n = 0;
            for (const h of held) {
              if (h.s > t) break;
              n = Math.max(0, n + h.d);
            }
            return n;
          };
          const short = res.name.slice(b.name.length + 1);
          if (res.mover && (keys.length || res.home !== null)) {
            const dot = el("circle", { class: "mover", "data-resource": res.name, r: 7 }, g);
            const slots = el("g", {}, g);
            const flag = el("path", { class: "failure", d: "", "data-failed": "" }, g);
            const tag = el("text", {}, g);
            tag.textContent = short;
            dyn.push((t) => {
              const p = at(t);
              if (!p) return;
              dot.setAttribute("cx", p.x);
              dot.setAttribute("cy", p.y);
              dot.setAttribute("fill", colour(stateAt(res.name, t)));
              tag.setAttribute("x", p.x + 9);
              tag.setAttribute("y", p.y - 8);
              slots.textContent = "";
              const n = holding(t);
              for (let i = 0; i < Math.min(n, 16); ++i) {
                el("circle", { class: "held", cx: p.x - 6 + 4 * (i % 4), cy: p.y + 11 + 4 * Math.floor(i / 4), r: 1.6 }, slots);
              }
              const f = lastAt(fails, t);
              const flagged = f && t - f.s <= 3;
              flag.setAttribute("d", flagged ? "M" + (p.x - 8) + "," + (p.y - 8) + "l16,16m0,-16l-16,16" : "");
              flag.setAttribute("data-failed", flagged ? f.act.slice(8) : "");
            });
          } else {
            // Equipment that does not move between places: a bar coloured by its state, with the
            // operation under way.
            const y = b.y + b.h - 20 - 16 * row++;
            const bar = el("rect", { class: "machine", "data-resource": res.name, x: b.x + 8, y: y, width: 14, height: 12 }, g);
            const text = el("text", { x: b.x + 26, y: y + 10 }, g);
            dyn.push((t) => {
              bar.setAttribute("fill", colour(stateAt(res.name, t)));
              const o = lastAt(ops, t);
              text.textContent = short + (o && o.e > t ? ": " + o.act : "");
            });
          }
        }
      } else {
        const n = b.servers || 1;
        const bars = [];
        for (let k = 0; k < n; ++k) {
          const who = n === 1 ? b.name : b.name + "#" + k;
          const h = b.h / n;
          bars.push([who, el("rect", { class: "machine", "data-resource": who, x: b.x, y: b.y + k * h, width: b.w, height: h, rx: n === 1 ? 4 : 0 }, g)]);
        }
        const sub = el("text", { x: b.x + 4, y: b.y + b.h - 5 }, g);
        const outs = records(b.name, "out"), ops = [];
        for (const [who] of bars) ops.push(records(who, "op"));
        dyn.push((t) => {
          for (const [who, rect] of bars) rect.setAttribute("fill", colour(stateAt(who, t)));
          if (b.role === "sink") sub.textContent = countTo(outs, t) + " out";
          else if (b.role === "source") sub.textContent = "";
          else {
            let busy = 0;
            for (const l of ops) { const o = lastAt(l, t); if (o && o.e > t) ++busy; }
            sub.textContent = busy ? busy + " at work" : "";
          }
        });
      }
    }

    // Counters since the window's start.
    const counters = root.querySelector(".counters");
    // Items out of the line's sinks are good ones; a reject bin's are scrapped.
    const bins = new Set(data.boxes.filter((b) => b.scrap).map((b) => b.name));
    const outs = [], scrapped = [], fails = new Map();
    for (const [key, l] of byResource) {
      const [who, kind] = key.split("\u0000");
      if (kind === "out") (bins.has(who) ? scrapped : outs).push(...l);
      if (kind === "failed") for (const r of l) {
        const k = r.act.slice(8);
        if (!fails.has(k)) fails.set(k, []);
        fails.get(k).push(r);
      }
    }
    outs.sort((a, b) => a.s - b.s);
    scrapped.sort((a, b) => a.s - b.s);
    for (const l of fails.values()) l.sort((a, b) => a.s - b.s);
    dyn.push((t) => {
      const out = countTo(outs, t);
      let failed = 0, parts = [];
      for (const [k, l] of fails) {
        const n = countTo(l, t);
        failed += n;
        parts.push("<span>" + k + ": " + n + "</span>");
      }
      const hours = (t - data.from) / 3600;
      // Out of the line: good items at its sinks, scrap in its reject bins.
      const binned = countTo(scrapped, t);
      counters.innerHTML = "<span>items out: " + (out + binned) + "</span>" +
        "<span class=\"out\" data-count=\"" + out + "\">good items: " + out + "</span>" +
        "<span>failed: " + failed + "</span>" + parts.join("") +
        (bins.size ? "<span>in reject bins: " + binned + "</span>" : "") +
        "<span>throughput so far: " + (hours > 0 ? (out / hours).toFixed(1) : "-") + " /h</span>";
    });

    const legend = root.querySelector(".legend");
    for (const s of data.states) {
      legend.insertAdjacentHTML("beforeend", '<span><i style="background:' + data.colours[s] + '"></i>' + s + "</span>");
    }

    // Time and its controls.
    const clock = root.querySelector(".clock"), scrub = root.querySelector(".scrub");
    const play = root.querySelector(".play"), speed = root.querySelector(".speed");
    let now = data.from, timer = null, wall = 0;
    const draw = (t) => {
      now = Math.min(Math.max(t, data.from), data.to);
      for (const f of dyn) f(now);
      clock.textContent = now.toFixed(3) + " s";
      scrub.value = Math.round(1000 * (now - data.from) / Math.max(1e-9, data.to - data.from));
      root.dataset.time = now;
    };
    const stop = () => {
      if (timer !== null) clearInterval(timer);
      timer = null;
      play.textContent = "play";
    };
    const start = () => {
      if (now >= data.to) draw(data.from);
      wall = performance.now();
      timer = setInterval(() => {
        const w = performance.now();
        const t = now + (w - wall) / 1000 * Number(speed.value);
        wall = w;
        draw(t);
        if (now >= data.to) stop();
      }, 40);
      play.textContent = "pause";
    };
    play.addEventListener("click", () => (timer === null ? start() : stop()));
    scrub.addEventListener("input", () => {
      draw(data.from + (data.to - data.from) * Number(scrub.value) / 1000);
    });
    if (!hashControl) {
      draw(data.from);
      return;
    }
    const hash = new URLSearchParams(location.hash.slice(1));
    if (hash.has("speed")) speed.value = hash.get("speed");
    draw(hash.has("t") ? Number(hash.get("t")) : data.from);
    if (hash.has("play")) start();
  };
})();
