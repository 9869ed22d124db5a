// The page's time plots, drawn with uPlot from the JSON in #chart-data.
// Every plot shares one time cursor with the replay (the replay's time, a
// red line) and one zoom on time. Each panel's element carries its cursor
// as data-cursor-t (s) and data-cursor-px (from the plot's left edge), and
// the body data-charts="ready" once all are drawn (or the error).
(function () {
  "use strict";
  var body = document.body;
  var holder = document.getElementById("chart-data");
  if (!holder) { body.setAttribute("data-charts", "none"); return; }
  try {
    var C = JSON.parse(holder.textContent);
    var replay = window.duetReplay || null;
    var plots = [];
    var cursor = replay ? replay.time() : null;
    var zooming = false;
    function fmt(v) {
      if (v == null) return "–";
      var a = Math.abs(v);
      return a !== 0 && (a < 1e-3 || a >= 1e5) ? v.toExponential(3) : v.toPrecision(4);
    }
    // Shades every other phase and the band; under the curves.
    function under(u) {
      var g = u.ctx, bb = u.bbox, p = u.panel;
      g.save();
      g.beginPath(); g.rect(bb.left, bb.top, bb.width, bb.height); g.clip();
      g.fillStyle = "rgba(0,0,0,0.05)";
      C.phases.forEach(function (ph, i) {
        if (i % 2 === 0) return;
        var x0 = u.valToPos(ph.start, "x", true), x1 = u.valToPos(ph.end, "x", true);
        g.fillRect(x0, bb.top, x1 - x0, bb.height);
      });
      if (p.band) {
        g.fillStyle = p.band.color + "40";
        g.beginPath();
        var b = p.band, n = b.t.length;
        for (var i = 0; i < n; i++) g[i ? "lineTo" : "moveTo"](u.valToPos(b.t[i], "x", true), u.valToPos(b.hi[i], "y", true));
        for (var j = n - 1; j >= 0; j--) g.lineTo(u.valToPos(b.t[j], "x", true), u.valToPos(b.lo[j], "y", true));
        g.closePath(); g.fill();
      }
      if (p.limit != null) {
        // Beyond the limits: red.
        g.fillStyle = "rgba(214,39,40,0.12)";
        var top = u.valToPos(p.limit, "y", true), bot = u.valToPos(-p.limit, "y", true);
        if (top > bb.top) g.fillRect(bb.left, bb.top, bb.width, top - bb.top);
        if (bot < bb.top + bb.height) g.fillRect(bb.left, bot, bb.width, bb.top + bb.height - bot);
      }
      g.restore();
    }
    // Phase names (on up to three rows, none overlapping; a phase too short
    // for any row is named by the hover) and the time cursor; over the curves.
    function over(u) {
      var g = u.ctx, bb = u.bbox, r = devicePixelRatio || 1;
      g.save();
      g.beginPath(); g.rect(bb.left, bb.top, bb.width, bb.height); g.clip();
      g.font = (12 * r) + "px sans-serif"; g.fillStyle = "#555"; g.textBaseline = "top"; g.textAlign = "left";
      var rows = [-Infinity, -Infinity, -Infinity];
      C.phases.forEach(function (ph) {
        var x = u.valToPos(ph.start, "x", true) + 3 * r;
        var w = g.measureText(ph.name).width;
        if (x + w < bb.left || x > bb.left + bb.width) return;
        for (var k = 0; k < rows.length; k++) {
          if (rows[k] < x) { rows[k] = x + w + 6 * r; g.fillText(ph.name, x, bb.top + (2 + 15 * k) * r); return; }
        }
      });
      if (cursor != null) {
        var px = u.valToPos(cursor, "x", true);
        g.strokeStyle = "#d62728"; g.lineWidth = 2 * r;
        g.beginPath(); g.moveTo(px, bb.top); g.lineTo(px, bb.top + bb.height); g.stroke();
      }
      g.restore();
    }
    // The cursor as the panel's element tells it, at once (uPlot draws on
    // its next commit).
    function mark(u) {
      if (cursor == null) return;
      var el = u.root.parentNode;
      el.setAttribute("data-cursor-t", String(cursor));
      el.setAttribute("data-cursor-px", String(u.valToPos(cursor, "x")));
    }
    function phaseAt(t) {
      for (var i = 0; i < C.phases.length; i++) if (t >= C.phases[i].start && t <= C.phases[i].end) return (i + 1) + " " + C.phases[i].name;
      return "–";
    }
    // Zoom on time: one plot's becomes every plot's.
    function zoomed(u, key) {
      if (key !== "x") return;
      mark(u);
      if (zooming) return;
      zooming = true;
      var s = u.scales.x;
      plots.forEach(function (o) { if (o !== u) o.setScale("x", { min: s.min, max: s.max }); });
      zooming = false;
    }
    function clicked(u, ev) {
      if (!replay) return;
      var rect = u.over.getBoundingClientRect();
      var t = u.posToVal(ev.clientX - rect.left, "x");
      replay.seekTime(t);
    }
    C.charts.forEach(function (fig) {
      var host = document.getElementById("chart-" + fig.id);
      if (!host) return;
      var width = Math.max(320, Math.floor((host.clientWidth || 1100) / fig.cols) - 12);
      fig.panels.forEach(function (p) {
        var el = document.createElement("div");
        el.className = "panel";
        host.appendChild(el);
        var series = [{ label: "t (s)", value: function (u, v) { return v == null ? "–" : v.toFixed(3) + " (phase " + phaseAt(v) + ")"; } }];
        p.series.forEach(function (s) {
          series.push({ label: s.label, stroke: s.color, width: s.dash ? 2 : 1.25, dash: s.dash ? [6, 4] : undefined, spanGaps: false, points: { show: false }, value: function (u, v) { return fmt(v); } });
        });
        var axis = { font: "12px sans-serif", labelFont: "bold 12px sans-serif", grid: { stroke: "#e6e6e6", width: 1 }, ticks: { stroke: "#ccc", width: 1 } };
        var u = new uPlot({
          title: p.title,
          width: width,
          height: 230,
          scales: { x: { time: false, min: 0, max: C.end } },
          series: series,
          axes: [Object.assign({ label: "time (s)" }, axis), Object.assign({ label: p.unit, size: 64 }, axis)],
          cursor: { sync: { key: "duet" }, drag: { x: true, y: false } },
          legend: { live: true },
          hooks: { drawClear: [under], draw: [over], setScale: [zoomed] }
        }, [p.t].concat(p.series.map(function (s) { return s.y; })), el);
        u.panel = p;
        // A drag zooms (and uPlot stops its click); a click moves the replay.
        u.over.addEventListener("click", function (ev) { clicked(u, ev); });
        plots.push(u);
        mark(u);
      });
    });
    window.duetCharts = plots;
    document.addEventListener("duet:time", function (ev) {
      cursor = ev.detail.t;
      plots.forEach(function (u) { mark(u); u.redraw(false); });
    });
    body.setAttribute("data-charts", "ready");
  } catch (e) {
    body.setAttribute("data-charts", "error: " + (e && e.message ? e.message : e));
  }
})();
