(function () {
  "use strict";
  var body = document.body;
  function fail(e) { body.setAttribute("data-replay", "error: " + (e && e.message ? e.message : e)); }
  window.addEventListener("error", function (ev) { fail(ev.message); });
  var holder = document.getElementById("replay-data");
  if (!holder) { body.setAttribute("data-replay", "none"); return; }
  try {
    var D = JSON.parse(holder.textContent);
    var canvas = document.getElementById("replay-canvas");
    var g = canvas.getContext("2d");
    var slider = document.getElementById("replay-slider");
    var button = document.getElementById("replay-play");
    var label = document.getElementById("replay-time");
    var b = D.bounds, W = canvas.width, H = canvas.height, pad = 24;
    var scale = Math.min((W - 2 * pad) / (b[1] - b[0]), (H - 2 * pad) / (b[3] - b[2]));
    var ox = (W - scale * (b[1] - b[0])) / 2, oy = (H - scale * (b[3] - b[2])) / 2;
    function X(x) { return ox + (x - b[0]) * scale; }
    function Y(y) { return H - oy - (y - b[2]) * scale; }
    var nobj = D.objects.length, NEWTON = 0.004;
    var M = D.marked || { links: [], boxes: [], objects: [] };
    function arrow(x, y, fx, fy) {
      var x2 = x + fx * NEWTON, y2 = y + fy * NEWTON;
      var len = Math.hypot(fx, fy) * NEWTON * scale;
      if (len < 2) return;
      g.strokeStyle = g.fillStyle = "#d62728"; g.lineWidth = 2;
      g.beginPath(); g.moveTo(X(x), Y(y)); g.lineTo(X(x2), Y(y2)); g.stroke();
      var a = Math.atan2(Y(y2) - Y(y), X(x2) - X(x)), h = Math.min(8, len / 2);
      g.beginPath(); g.moveTo(X(x2), Y(y2));
      g.lineTo(X(x2) - h * Math.cos(a - 0.4), Y(y2) - h * Math.sin(a - 0.4));
      g.lineTo(X(x2) - h * Math.cos(a + 0.4), Y(y2) - h * Math.sin(a + 0.4));
      g.closePath(); g.fill();
    }
    function draw(i) {
      var f = D.frames[i];
      g.fillStyle = "#ffffff"; g.fillRect(0, 0, W, H);
      g.strokeStyle = "#eeeeee"; g.lineWidth = 1;
      for (var gx = Math.ceil(b[0] * 10) / 10; gx <= b[1]; gx += 0.1) { g.beginPath(); g.moveTo(X(gx), 0); g.lineTo(X(gx), H); g.stroke(); }
      for (var gy = Math.ceil(b[2] * 10) / 10; gy <= b[3]; gy += 0.1) { g.beginPath(); g.moveTo(0, Y(gy)); g.lineTo(W, Y(gy)); g.stroke(); }
      g.fillStyle = "#a0a0a0";
      D.fixtures.forEach(function (r) { g.fillRect(X(r[0]), Y(r[3]), (r[2] - r[0]) * scale, (r[3] - r[1]) * scale); });
      // What a plan's finding names, red.
      g.strokeStyle = "#d62728"; g.lineWidth = 3;
      M.boxes.forEach(function (i) { var r = D.fixtures[i]; if (r) g.strokeRect(X(r[0]), Y(r[3]), (r[2] - r[0]) * scale, (r[3] - r[1]) * scale); });
      var phase = D.phases[f[1]] || { name: "", object: -1 };
      for (var o = 0; o < nobj; o++) {
        var k = 22 + 3 * o, x = f[k], y = f[k + 1], a = f[k + 2];
        var w = D.objects[o][0] / 2, h = D.objects[o][1] / 2, c = Math.cos(a), s = Math.sin(a);
        g.beginPath();
        [[-w, -h], [w, -h], [w, h], [-w, h]].forEach(function (p, j) {
          var px = X(x + c * p[0] - s * p[1]), py = Y(y + s * p[0] + c * p[1]);
          if (j === 0) g.moveTo(px, py); else g.lineTo(px, py);
        });
        g.closePath();
        g.fillStyle = o === phase.object ? "rgba(255,127,14,0.55)" : "rgba(255,127,14,0.25)";
        var red = M.objects.indexOf(o) >= 0;
        g.fill(); g.strokeStyle = red ? "#d62728" : "#c05a00"; g.lineWidth = red ? 3 : 1.5; g.stroke();
      }
      ["#1f77b4", "#2ca02c"].forEach(function (color, arm) {
        var k = 2 + 8 * arm;
        g.strokeStyle = color; g.lineWidth = 5; g.lineCap = "round";
        g.beginPath(); g.moveTo(X(f[k]), Y(f[k + 1]));
        for (var j = 1; j < 4; j++) g.lineTo(X(f[k + 2 * j]), Y(f[k + 2 * j + 1]));
        g.stroke();
        M.links.forEach(function (l) {
          if (l[0] !== arm) return;
          var j = k + 2 * l[1];
          g.strokeStyle = "#d62728"; g.lineWidth = 7;
          g.beginPath(); g.moveTo(X(f[j]), Y(f[j + 1])); g.lineTo(X(f[j + 2]), Y(f[j + 3])); g.stroke();
        });
        g.fillStyle = "#333333";
        for (var j2 = 0; j2 < 4; j2++) { g.beginPath(); g.arc(X(f[k + 2 * j2]), Y(f[k + 2 * j2 + 1]), j2 === 0 ? 5 : 3, 0, 2 * Math.PI); g.fill(); }
        arrow(f[k + 6], f[k + 7], f[18 + 2 * arm], f[19 + 2 * arm]);
      });
      g.fillStyle = "#222222"; g.font = "14px sans-serif";
      g.fillText("t = " + f[0].toFixed(3) + " s   phase " + (f[1] + 1) + ": " + phase.name, 10, 20);
      g.fillStyle = "#d62728"; g.font = "12px sans-serif";
      g.fillText((D.measured ? "measured" : "planned") + " tip forces (1 cm = 2.5 N)", 10, H - 10);
      label.textContent = f[0].toFixed(3) + " s";
      shown = i;
      // The plots' cursors follow (charts.js).
      document.dispatchEvent(new CustomEvent("duet:time", { detail: { t: f[0], index: i } }));
    }
    var shown = 0;
    // The frame nearest to time t.
    function nearest(t) {
      var lo = 0, hi = D.frames.length - 1;
      while (lo < hi) { var mid = (lo + hi) >> 1; if (D.frames[mid][0] < t) lo = mid + 1; else hi = mid; }
      if (lo > 0 && t - D.frames[lo - 1][0] < D.frames[lo][0] - t) lo--;
      return lo;
    }
    window.duetReplay = {
      time: function () { return D.frames[shown][0]; },
      seekTime: function (t) { slider.value = nearest(t); slider.dispatchEvent(new Event("input")); }
    };
    var timer = null;
    function stop() { if (timer !== null) { clearInterval(timer); timer = null; button.textContent = "\u25b6 play"; } }
    function play() {
      if (+slider.value >= D.frames.length - 1) slider.value = 0;
      var last = D.frames.length - 1, t0 = D.frames[+slider.value][0], w0 = Date.now();
      timer = setInterval(function () {
        var t = t0 + (Date.now() - w0) / 1000, i = +slider.value;
        while (i < last && D.frames[i + 1][0] <= t) i++;
        slider.value = i; draw(i);
        if (i >= last) stop();
      }, 33);
      button.textContent = "\u275a\u275a pause";
    }
    button.addEventListener("click", function () { if (timer === null) play(); else stop(); });
    slider.addEventListener("input", function () { stop(); draw(+slider.value); });
    draw(0);
    // Open where the run failed, else one frame in.
    slider.value = Math.min(D.open > 0 ? D.open : 1, D.frames.length - 1);
    slider.dispatchEvent(new Event("input"));
    if (!body.getAttribute("data-replay").startsWith("error")) body.setAttribute("data-replay", "ready");
  } catch (e) { fail(e); }
})();
