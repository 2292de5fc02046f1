// Draws a cindy report from the JSON in #report-data: the map with paths
// and the hidden truth (a layer, off by default), a time slider that
// moves everyone and shows what the robot knew, the dialogue, a Gantt
// chart of actions and plans, and the goal outcomes. `#t=12.5` in the URL
// opens the page at that time.
(function () {
  'use strict';
  const started = performance.now();
  const R = JSON.parse(document.getElementById('report-data').textContent);
  const NS = 'http://www.w3.org/2000/svg';
  const CELL = 30;
  const byId = (id) => document.getElementById(id);
  const fmt = (t) => t.toFixed(1) + ' s';

  function svg(tag, attrs, parent) {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function node(tag, attrs, text, parent) {
    const e = document.createElement(tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined && text !== null) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  function tip(e, text) {
    svg('title', {}, e).textContent = text;
    return e;
  }
  function speakerName(id) {
    const m = /^cmdr(.+)$/.exec(id);
    if (m) return 'Commander ' + m[1];
    return id.charAt(0).toUpperCase() + id.slice(1);
  }
  function initial(name) {
    const m = /[A-Z]/.exec(name);
    return m ? m[0] : name.charAt(0).toUpperCase();
  }

  document.body.classList.add(R.kind);
  const M = R.map;
  let now = 0;

  // ---- summary ---------------------------------------------------------
  const steps = R.plans.reduce((n, p) => n + p.steps.length, 0);
  byId('summary').textContent = R.kind === 'plan'
    ? `${steps} steps, makespan ${R.makespan.toFixed(3)}, up to ${R.concurrency} running at once; ${R.stop}`
    : `${R.actions.length} actions, ${R.plans.length} planning rounds` +
      (R.kind === 'run' ? `, ${R.chat.length} dialogue lines` : '') + `; ended after ${fmt(R.end)}: ${R.stop}`;

  // ---- map -------------------------------------------------------------
  const marks = {};
  const doorCells = [];
  const locBox = [];
  const centre = (p) => [p[1] * CELL + CELL / 2, p[0] * CELL + CELL / 2];

  function drawMap() {
    const map = byId('map');
    const rows = M.grid.length;
    const cols = rows ? M.grid[0].length : 0;
    map.setAttribute('viewBox', `0 0 ${cols * CELL} ${rows * CELL}`);
    map.setAttribute('width', cols * CELL);
    map.setAttribute('height', rows * CELL);
    const floor = svg('g', { id: 'floor' }, map);
    for (let r = 0; r < rows; r++) {
      let c = 0;
      while (c < cols) {
        const code = M.grid[r][c];
        let e = c;
        while (e + 1 < cols && M.grid[r][e + 1] === code) e++;
        if (code >= 0) {
          const b = locBox[code] || (locBox[code] = { top: r, bottom: r, cols: [] });
          b.bottom = r;
          if (r === b.top) for (let k = c; k <= e; k++) b.cols.push(k);
        } else if (code <= -3) {
          const k = -3 - code;
          (doorCells[k] = doorCells[k] || []).push([r, c, e]);
        }
        if (code !== -1) {
          const rect = svg('rect', { x: c * CELL, y: r * CELL, width: (e - c + 1) * CELL, height: CELL }, floor);
          if (code >= 0) {
            rect.setAttribute('class', M.locations[code].kind === 'hallway' ? 'floor-hallway' : 'floor-room');
            tip(rect, M.locations[code].name);
          } else if (code === -2) {
            rect.setAttribute('class', 'wall');
          } else {
            const d = M.doors[-3 - code];
            rect.setAttribute('class', 'door');
            rect.setAttribute('data-door', -3 - code);
            rect.setAttribute('fill', d.colour);
            tip(rect, `${d.colour} door between ${d.joins[0]} and ${d.joins[1]}`);
          }
        }
        c = e + 1;
      }
    }
    const labels = svg('g', { id: 'labels' }, map);
    M.locations.forEach((l, k) => {
      const b = locBox[k];
      if (!b) return;
      const x = (b.cols.reduce((s, c) => s + c, 0) / b.cols.length) * CELL + CELL / 2;
      // Labels sit over the wall above the location, so they never hide
      // whoever stands in it.
      const y = Math.max(b.top * CELL - 4, 11);
      svg('text', { x, y, class: 'room-label' }, labels).textContent = l.name;
      l.labelAt = [x, y];
    });
    for (const h of M.hallway_ends) {
      const [x, y] = centre(h.entrance);
      tip(svg('path', { d: `M${x - 6} ${y - 6} L${x + 6} ${y} L${x - 6} ${y + 6} Z`, class: 'entrance' }, labels),
        `entrance of ${h.hallway}`);
      const end = M.locations.find((l) => l.name === h.end_room);
      if (end && end.labelAt) {
        svg('text', { x: end.labelAt[0], y: end.labelAt[1] + 15, class: 'end-label' }, labels)
          .textContent = `end of ${h.hallway}`;
      }
    }
    const paths = svg('g', { id: 'paths' }, map);
    const points = (track) => [track.start].concat(...track.legs.map((l) => l.path)).map(centre);
    svg('polyline', { points: points(M.robot).join(' '), class: 'path-robot' }, paths);
    marks.robotDone = svg('polyline', { points: '', class: 'path-robot-done', id: 'robot-done' }, paths);
    M.humans.forEach((h) => {
      if (h.legs.length) svg('polyline', { points: points(h).join(' '), class: 'path-human' }, paths);
    });
    const truth = svg('g', { id: 'truth-layer', class: 'off' }, map);
    marks.items = M.items.map((it) => {
      const g = svg('g', { class: 'item-truth-mark' }, truth);
      tip(svg('rect', { x: -5, y: -5, width: 10, height: 10, class: 'item-truth' }, g),
        `${it.name} (${it.type_name}; ${it.attributes.join(', ')}): hidden truth`);
      svg('text', { x: 7, y: 3, class: 'item-truth-label' }, g).textContent = it.name;
      return g;
    });
    marks.blocked = M.blocked.map((b) => {
      const cells = b.door === null ? [] : doorCells[b.door] || [];
      const g = svg('g', { class: 'blocked-mark' }, truth);
      for (const [r, c, e] of cells) {
        const x0 = c * CELL, x1 = (e + 1) * CELL, y0 = r * CELL, y1 = y0 + CELL;
        svg('path', { d: `M${x0} ${y0} L${x1} ${y1} M${x1} ${y0} L${x0} ${y1}`, stroke: '#d00', 'stroke-width': 3 }, g);
      }
      tip(g, `from ${fmt(b.time)} the passage between ${b.between[0]} and ${b.between[1]} is blocked (hidden truth)`);
      return g;
    });
    const people = svg('g', { id: 'people' }, map);
    marks.humans = M.humans.map((h) => {
      const g = svg('g', { class: 'human-mark', 'data-name': h.name }, people);
      tip(svg('circle', { r: 7, class: 'human' }, g), `${h.name} (human)`);
      svg('text', { class: 'mark-text' }, g).textContent = initial(h.name);
      return g;
    });
    const rg = svg('g', { id: 'robot-mark' }, people);
    marks.robot = tip(svg('circle', { id: 'robot', r: 8, cx: 0, cy: 0 }, rg), `${M.robot.name} (robot)`);
    marks.robotGroup = rg;
    svg('text', { class: 'mark-text' }, rg).textContent = initial(M.robot.name);
    const legend = byId('legend');
    for (const [c, text] of [['#d62728', `${M.robot.name} (robot) and its path`], ['#1f77b4', 'humans'],
      ['#999', 'items where they really are (hidden truth, when switched on)'], ['#8a5a00', 'hallway entrance']]) {
      node('span', { style: `--c:${c}` }, text, legend);
    }
  }

  function posAt(track, t) {
    let p = track.start;
    for (const leg of track.legs) {
      if (t < leg.start) break;
      const path = leg.path;
      if (t >= leg.end || leg.end <= leg.start) {
        p = path[path.length - 1];
        continue;
      }
      const f = ((t - leg.start) / (leg.end - leg.start)) * (path.length - 1);
      const k = Math.floor(f);
      const a = path[k];
      const b = path[Math.min(k + 1, path.length - 1)];
      return [a[0] + (b[0] - a[0]) * (f - k), a[1] + (b[1] - a[1]) * (f - k)];
    }
    return p;
  }

  function walked(track, t) {
    const out = [track.start];
    for (const leg of track.legs) {
      if (t < leg.start) break;
      if (t >= leg.end) {
        out.push(...leg.path);
      } else {
        const f = ((t - leg.start) / (leg.end - leg.start)) * (leg.path.length - 1);
        out.push(...leg.path.slice(0, Math.floor(f) + 1), posAt(track, t));
        break;
      }
    }
    return out.map(centre).join(' ');
  }

  function locationAt(p) {
    const code = M.grid[Math.round(p[0])][Math.round(p[1])];
    if (code >= 0) return M.locations[code].name;
    if (code <= -3) return `the ${M.doors[-3 - code].colour} door`;
    return '?';
  }

  function placeAt(item, t) {
    let p = item.places[0];
    for (const q of item.places) if (q.time <= t) p = q;
    return p;
  }

  function updateMap(t) {
    const rp = posAt(M.robot, t);
    const [x, y] = centre(rp);
    marks.robot.setAttribute('cx', x.toFixed(1));
    marks.robot.setAttribute('cy', y.toFixed(1));
    marks.robotGroup.lastChild.setAttribute('x', x.toFixed(1));
    marks.robotGroup.lastChild.setAttribute('y', y.toFixed(1));
    marks.robotDone.setAttribute('points', walked(M.robot, t));
    const where = [`${M.robot.name} in ${locationAt(rp)}`];
    const humanXY = M.humans.map((h, k) => {
      const p = posAt(h, t);
      // Humans stand beside the anchor, so the robot never hides them.
      const [hx, hy] = centre(p);
      const ox = hx + 17 + 16 * k, oy = hy + 3;
      const g = marks.humans[k];
      g.firstChild.setAttribute('cx', ox);
      g.firstChild.setAttribute('cy', oy);
      g.lastChild.setAttribute('x', ox);
      g.lastChild.setAttribute('y', oy);
      where.push(`${h.name} in ${locationAt(p)}`);
      return [ox, oy];
    });
    M.items.forEach((it, k) => {
      const p = placeAt(it, t);
      let xy = null;
      if (p.place === 'at') xy = centre(p.cell);
      else if (p.place === 'held') xy = [x + 9, y + 9];
      else if (p.place === 'with') xy = [humanXY[p.human][0] + 8, humanXY[p.human][1] + 8];
      const g = marks.items[k];
      g.style.display = xy ? '' : 'none';
      if (xy) g.setAttribute('transform', `translate(${xy[0].toFixed(1)} ${xy[1].toFixed(1)})`);
    });
    M.blocked.forEach((b, k) => {
      marks.blocked[k].style.display = b.time <= t ? '' : 'none';
    });
    byId('where').textContent = where.join('; ');
  }

  // ---- what the robot knew ---------------------------------------------
  function list(parent, heading, items, empty) {
    node('h3', {}, heading, parent);
    if (!items.length) {
      node('p', {}, empty, parent);
      return;
    }
    const ul = node('ul', {}, null, parent);
    for (const [text, cls, title] of items) {
      const li = node('li', cls ? { class: cls } : {}, text, ul);
      if (title) li.title = title;
    }
  }

  function goalAt(g, t) {
    if ((g.status === 'achieved' || g.status === 'dropped') && g.at !== null) {
      return g.at <= t ? `${g.status} at ${fmt(g.at)}` : 'open';
    }
    if (t >= R.end) return g.status + (g.reason ? ` (${g.reason})` : '');
    return `open (ends ${g.status}${g.reason ? ': ' + g.reason : ''})`;
  }

  function updateMind(t) {
    const mind = byId('mind');
    mind.textContent = '';
    const past = R.knowledge.filter((k) => k.time <= t);
    const latest = past.length ? past[past.length - 1].time : -1;
    const beliefs = new Map();
    const gone = [];
    for (const k of past) {
      if (k.source !== 'belief') continue;
      if (k.change === 'removed') {
        beliefs.delete(k.text);
        if (k.time === latest) gone.push([k.text, 'gone', `retracted at ${fmt(k.time)}`]);
      } else {
        beliefs.set(k.text, k);
      }
    }
    const held = [...beliefs.values()].reverse()
      .map((k) => [`${k.text} ${k.confidence}`, k.time === latest ? 'new' : '', `since ${fmt(k.time)}`]);
    if (R.kind === 'run') list(mind, `Beliefs (${beliefs.size})`, gone.concat(held), 'none yet');
    const plan = R.plans.filter((p) => p.time <= t).pop();
    if (plan) {
      list(mind, `Plan ${plan.round} (made at ${fmt(plan.time)}: ${plan.reason})`,
        plan.steps.map((s) => [`${fmt(s.start)} ${s.action} [${s.duration}]`,
          s.start <= t && t < s.start + s.duration ? 'new' : '']).concat(
          plan.skipped.map((s) => [`skips ${s}`, ''])), 'nothing left to do');
    }
    const recent = (source) => past.filter((k) => k.source === source).reverse()
      .map((k) => [`${fmt(k.time)} ${k.text}`, k.time === latest ? 'new' : '']);
    list(mind, 'Sensed', recent('sensed'), 'nothing yet');
    list(mind, 'Problem updates (runtime objects, learned facts)', recent('update'), 'none yet');
    if (R.kind === 'run') list(mind, 'Goal manager decisions', recent('goal'), 'none yet');
    list(mind, 'Goals', R.goals.map((g) => [`${g.goal}: ${goalAt(g, t)}`, '']), 'none');
  }

  // The simulator's truth, apart from what the robot knew.
  function updateTruth(t) {
    const box = byId('truth-box');
    box.textContent = '';
    if (!byId('truth').checked) return;
    list(box, "Hidden truth at " + fmt(t) + " (the simulator's, not the robot's)",
      M.items.map((it) => {
        const p = placeAt(it, t);
        const where = p.place === 'at' ? `in ${p.location}` : p.place === 'with' ? `with ${M.humans[p.human].name}` : p.place;
        return [`${it.name} (${it.type_name}; ${it.attributes.join(', ')}) ${where}`, ''];
      }).concat(R.faults.filter((f) => f.time <= t).map((f) => [`${fmt(f.time)} ${f.text}`, ''])), 'no items');
  }

  // ---- dialogue --------------------------------------------------------
  const chatLines = R.chat.map((c) => {
    const li = node('li', { class: 'chat-line' + (c.robot ? ' robot' : ''), 'data-time': c.time }, null, byId('chat'));
    node('time', {}, fmt(c.time), li);
    node('span', { class: 'who' }, speakerName(c.speaker) + ':', li);
    node('span', { class: 'said' }, c.text, li);
    li.addEventListener('click', () => setTime(c.time));
    return li;
  });

  function updateChat(t, follow) {
    let last = null;
    R.chat.forEach((c, k) => {
      const li = chatLines[k];
      li.classList.toggle('future', c.time > t + 1e-9);
      li.classList.remove('now');
      if (c.time <= t + 1e-9) last = li;
    });
    if (last) {
      last.classList.add('now');
      if (follow) {
        const chat = byId('chat');
        chat.scrollTop = Math.max(0, last.offsetTop - chat.offsetTop - chat.clientHeight / 2);
      }
    }
  }

  // ---- Gantt chart -----------------------------------------------------
  const LABEL = 250;
  const ROW = 16;
  const span = Math.max(R.end, 1);
  const room = (byId('gantt-box').clientWidth || 1200) - LABEL - 140;
  const perSecond = Math.max(4, Math.min(80, room / span));
  const xOf = (t) => LABEL + t * perSecond;
  let cursor = null;

  function niceStep(total) {
    for (const s of [0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000]) if (total / s <= 15) return s;
    return Math.ceil(total / 15);
  }

  function bar(parent, y, start, duration, cls, label, title) {
    const w = Math.max(duration * perSecond, 2);
    const rect = tip(svg('rect', { x: xOf(start), y: y + 2, width: w, height: ROW - 4, class: cls }, parent), title);
    const chars = Math.floor((w - 4) / 6.2);
    if (chars >= 3) {
      const text = label.length > chars ? label.slice(0, chars - 1) + '…' : label;
      svg('text', { x: xOf(start) + 2, y: y + ROW - 5, class: 'bar-text' }, parent).textContent = text;
    }
    return rect;
  }

  function rowLabel(parent, y, text, title) {
    const max = 40;
    const shown = text.length > max ? text.slice(0, max - 1) + '…' : text;
    tip(svg('text', { x: 4, y: y + ROW - 4, class: 'row-label' }, parent), title || text).textContent = shown;
    svg('line', { x1: 0, x2: xOf(span) + 30, y1: y + ROW, y2: y + ROW, class: 'row-line' }, parent);
  }

  function drawGantt() {
    const g = byId('gantt');
    const axis = svg('g', { class: 'axis' }, g);
    const body = svg('g', { transform: 'translate(0 22)' }, g);
    let y = 0;
    if (R.kind !== 'plan') {
      rowLabel(body, y, 'executed actions');
      for (const a of R.actions) {
        const seen = a.observations.length ? '; sees ' + a.observations.join(', ') : '';
        bar(body, y, a.start, a.end - a.start, 'action-bar' + (a.ok ? '' : ' failed'), a.command.replace(/^\(|\)$/g, ''),
          `${a.command} ${fmt(a.start)}–${fmt(a.end)}: ${a.outcome}${seen}`);
      }
      y += ROW;
      rowLabel(body, y, 'sensing results and faults');
      for (const a of R.actions) {
        if (!a.observations.length) continue;
        tip(svg('circle', { cx: xOf(a.end), cy: y + ROW / 2, r: 4, class: 'sense-mark' }, body),
          `${fmt(a.end)} sensed: ${a.observations.join(', ')}`);
      }
      for (const f of R.faults) {
        const x = xOf(f.time), c = y + ROW / 2;
        tip(svg('path', { d: `M${x} ${c - 6} L${x + 5} ${c + 5} L${x - 5} ${c + 5} Z`, class: 'fault-mark' }, body),
          `${fmt(f.time)} fault (hidden truth): ${f.text}`);
      }
      for (const a of R.actions) {
        if (a.ok) continue;
        const x = xOf(a.end), c = y + ROW / 2;
        tip(svg('path', { d: `M${x - 4} ${c - 4} L${x + 4} ${c + 4} M${x + 4} ${c - 4} L${x - 4} ${c + 4}`, stroke: '#d62728', 'stroke-width': 2 }, body),
          `${fmt(a.end)} ${a.command} ${a.outcome}`);
      }
      y += ROW;
      if (R.chat.length) {
        rowLabel(body, y, 'dialogue');
        for (const c of R.chat) {
          const x = xOf(c.time), m = y + ROW / 2;
          tip(svg('path', { d: `M${x} ${m - 5} L${x + 4} ${m} L${x} ${m + 5} L${x - 4} ${m} Z`, class: 'speech-mark' }, body),
            `${fmt(c.time)} ${speakerName(c.speaker)}: ${c.text}`);
        }
        y += ROW;
      }
    }
    for (const p of R.plans) {
      const lanes = p.steps.reduce((n, s) => Math.max(n, s.lane + 1), 1);
      const head = R.kind === 'plan' ? 'plan' : `plan ${p.round} at ${fmt(p.time)}: ${p.reason}`;
      const skips = p.skipped.length ? '\nskips ' + p.skipped.join('\nskips ') : '';
      for (let lane = 0; lane < lanes; lane++) {
        const label = lane === 0 ? head : R.kind === 'plan' ? '' : '';
        rowLabel(body, y + lane * ROW, R.kind === 'plan' ? `lane ${lane + 1}` : label, head + skips);
      }
      if (R.kind !== 'plan') {
        svg('line', { x1: xOf(p.time), x2: xOf(p.time), y1: y, y2: y + lanes * ROW, stroke: '#3182bd' }, body);
      }
      for (const s of p.steps) {
        bar(body, y + s.lane * ROW, s.start, s.duration, 'plan-bar', s.action,
          `${s.action}: ${s.start.toFixed(3)} + ${s.duration.toFixed(3)}`);
      }
      y += lanes * ROW;
    }
    if (R.makespan !== null) {
      const x = xOf(R.makespan);
      svg('line', { x1: x, x2: x, y1: -4, y2: y, class: 'makespan' }, body);
      svg('text', { x: x + 4, y: y + 12, class: 'makespan-text' }, body).textContent =
        `makespan ${R.makespan.toFixed(3)}`;
      y += 16;
    }
    const step = niceStep(span);
    for (let t = 0; t <= span + 1e-9; t += step) {
      svg('line', { x1: xOf(t), x2: xOf(t), y1: 16, y2: 22 + y }, axis);
      svg('text', { x: xOf(t) + 2, y: 12 }, axis).textContent = (Math.round(t * 10) / 10) + ' s';
    }
    cursor = svg('line', { id: 'cursor', x1: LABEL, x2: LABEL, y1: 14, y2: 22 + y }, g);
    g.setAttribute('width', Math.ceil(xOf(span) + 130));
    g.setAttribute('height', 30 + y);
    g.addEventListener('click', (e) => {
      const box = g.getBoundingClientRect();
      const t = (e.clientX - box.left - LABEL) / perSecond;
      if (t >= 0) setTime(t);
    });
  }

  // ---- goals -----------------------------------------------------------
  function drawGoals() {
    if (R.kind === 'plan') {
      if (!R.goals.length) byId('goals-panel').style.display = 'none';
      byId('goals-panel').querySelector('h2').textContent = 'Soft goals the plan skips';
    }
    const body = document.querySelector('#goals tbody');
    for (const g of R.goals) {
      const tr = node('tr', { class: 'goal-row' }, null, body);
      node('td', {}, g.goal, tr);
      node('td', {}, g.reward === null ? 'hard' : String(g.reward), tr);
      node('td', { class: g.status }, g.status + (g.at !== null ? ` at ${fmt(g.at)}` : ''), tr);
      node('td', {}, g.reason || '', tr);
    }
    if (!R.goals.length) {
      node('td', { colspan: 4 }, 'no goals', node('tr', {}, null, body));
    }
  }

  // ---- time ------------------------------------------------------------
  const slider = byId('slider');
  slider.max = span;

  function setTime(t, follow) {
    now = Math.max(0, Math.min(span, t));
    slider.value = now;
    byId('clock').textContent = fmt(now);
    byId('mind-time').textContent = fmt(now);
    document.body.setAttribute('data-t', now.toFixed(3));
    if (M) {
      updateMap(now);
      updateTruth(now);
    }
    if (R.kind !== 'plan') {
      updateMind(now);
      updateChat(now, follow);
    }
    if (cursor) {
      cursor.setAttribute('x1', xOf(now));
      cursor.setAttribute('x2', xOf(now));
    }
  }

  let timer = null;
  function stop() {
    clearInterval(timer);
    timer = null;
    byId('play').textContent = '▶ play';
  }
  byId('play').addEventListener('click', () => {
    if (timer) return stop();
    if (now >= span) setTime(0);
    byId('play').textContent = '⏸ pause';
    const step = Math.max(span / 300, 0.1);
    timer = setInterval(() => {
      setTime(now + step, true);
      if (now >= span) stop();
    }, 50);
  });
  slider.addEventListener('input', () => setTime(parseFloat(slider.value), true));
  byId('truth').addEventListener('change', () => {
    byId('truth-layer').classList.toggle('off', !byId('truth').checked);
    setTime(now);
  });

  if (M) drawMap();
  drawGantt();
  drawGoals();
  if (/truth/.test(location.hash)) {
    byId('truth').checked = true;
    byId('truth-layer').classList.remove('off');
  }
  const hash = /t=([0-9.]+)/.exec(location.hash);
  setTime(hash ? parseFloat(hash[1]) : 0);
  const ms = (performance.now() - started).toFixed(1);
  byId('render-ms').textContent = ms;
  document.body.setAttribute('data-render-ms', ms);
})();
