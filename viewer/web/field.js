// Drawing the field, robots, ball, raw detections and the AI's intentions on a canvas.
// Field frame: metres, x to the right, y up (SSL-Vision's frame); the view maps it to CSS
// pixels with a scale and a pan, fitted to the canvas unless the user zoomed or panned.

export const COLOURS = {
  blue: '#1f5eff', yellow: '#ffd000', ball: '#ff7a00', grass: '#1d6b33', line: '#f4f4f4',
  blueText: '#d8e4ff', yellowText: '#2b2400',
};
const CAMERA_COLOURS = ['#ff4fd8', '#4fffe8', '#ffa84f', '#b6ff4f', '#4f8bff', '#ff4f4f', '#e0e0e0', '#a07bff'];

export class View {
  constructor(canvas) {
    this.canvas = canvas;
    this.scale = 50; // px per m
    this.cx = 0; this.cy = 0; // field point at the canvas centre
    this.fitted = true;
    this.geometry = null; // from the server's hello
  }
  fit() {
    const g = this.geometry; if (!g) return;
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    const fw = g.length_m + 2 * g.boundary_width_m + 0.4, fh = g.width_m + 2 * g.boundary_width_m + 0.4;
    this.scale = Math.max(1, Math.min(w / fw, h / fh));
    this.cx = 0; this.cy = 0; this.fitted = true;
  }
  toPx(x, y) {
    return [this.canvas.clientWidth / 2 + (x - this.cx) * this.scale,
            this.canvas.clientHeight / 2 - (y - this.cy) * this.scale];
  }
  toField(px, py) {
    return [(px - this.canvas.clientWidth / 2) / this.scale + this.cx,
            -(py - this.canvas.clientHeight / 2) / this.scale + this.cy];
  }
  zoomAt(px, py, factor) {
    const [fx, fy] = this.toField(px, py);
    this.scale = Math.min(5000, Math.max(5, this.scale * factor));
    const [nx, ny] = this.toField(px, py);
    this.cx += fx - nx; this.cy += fy - ny; this.fitted = false;
  }
  panBy(dpx, dpy) { this.cx -= dpx / this.scale; this.cy += dpy / this.scale; this.fitted = false; }
}

function line(ctx, pts) {
  ctx.beginPath(); ctx.moveTo(pts[0][0], pts[0][1]);
  for (let i = 1; i < pts.length; ++i) ctx.lineTo(pts[i][0], pts[i][1]);
  ctx.stroke();
}

function arrow(ctx, view, x0, y0, x1, y1, colour, dashed) {
  const [a, b] = view.toPx(x0, y0), [c, d] = view.toPx(x1, y1);
  ctx.save(); ctx.strokeStyle = colour; ctx.fillStyle = colour; ctx.lineWidth = 2;
  if (dashed) ctx.setLineDash([6, 4]);
  line(ctx, [[a, b], [c, d]]);
  ctx.setLineDash([]);
  const ang = Math.atan2(d - b, c - a), s = 8;
  ctx.beginPath(); ctx.moveTo(c, d);
  ctx.lineTo(c - s * Math.cos(ang - 0.4), d - s * Math.sin(ang - 0.4));
  ctx.lineTo(c - s * Math.cos(ang + 0.4), d - s * Math.sin(ang + 0.4));
  ctx.closePath(); ctx.fill(); ctx.restore();
}

export function drawField(ctx, view, g) {
  const hl = g.length_m / 2, hw = g.width_m / 2, bw = g.boundary_width_m;
  ctx.fillStyle = '#15512a';
  let [x0, y0] = view.toPx(-hl - bw, hw + bw), [x1, y1] = view.toPx(hl + bw, -hw - bw);
  ctx.fillRect(x0, y0, x1 - x0, y1 - y0);
  ctx.fillStyle = COLOURS.grass;
  [x0, y0] = view.toPx(-hl, hw); [x1, y1] = view.toPx(hl, -hw);
  ctx.fillRect(x0, y0, x1 - x0, y1 - y0);
  ctx.strokeStyle = COLOURS.line; ctx.lineWidth = Math.max(1, g.line_width_m * view.scale);
  ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
  line(ctx, [view.toPx(0, hw), view.toPx(0, -hw)]);
  line(ctx, [view.toPx(-hl, 0), view.toPx(hl, 0)]);
  const [cx, cy] = view.toPx(0, 0);
  ctx.beginPath(); ctx.arc(cx, cy, g.center_circle_radius_m * view.scale, 0, 2 * Math.PI); ctx.stroke();
  for (const s of [-1, 1]) {
    const gx = s * hl;
    if (g.defense_shape === 'stadium') {
      // quarter circles of defense_radius_m around the ends of the stretch, joined by a line
      const r = g.defense_radius_m, st = g.defense_stretch_m / 2, pts = [];
      for (let i = 0; i <= 16; ++i) { const a = (Math.PI / 2) * (i / 16); pts.push([gx - s * r * Math.sin(a) , st + r * Math.cos(a)]); }
      for (let i = 16; i >= 0; --i) { const a = (Math.PI / 2) * (i / 16); pts.push([gx - s * r * Math.sin(a), -st - r * Math.cos(a)]); }
      line(ctx, pts.map(([x, y]) => view.toPx(x, y)));
    } else {
      const d = g.defense_depth_m, w = g.defense_width_m / 2;
      line(ctx, [view.toPx(gx, w), view.toPx(gx - s * d, w), view.toPx(gx - s * d, -w), view.toPx(gx, -w)]);
    }
    // goal: posts and back
    ctx.save(); ctx.strokeStyle = '#cfd8dc'; ctx.lineWidth = Math.max(2, 0.02 * view.scale);
    const gw = g.goal_width_m / 2, gd = g.goal_depth_m;
    line(ctx, [view.toPx(gx, gw), view.toPx(gx + s * gd, gw), view.toPx(gx + s * gd, -gw), view.toPx(gx, -gw)]);
    ctx.restore();
    const pm = view.toPx(s * (hl - g.penalty_mark_distance_m), 0); // mark of the goal on side s
    if (g.penalty_mark_distance_m < g.length_m) {
      ctx.fillStyle = COLOURS.line; ctx.beginPath(); ctx.arc(pm[0], pm[1], 2, 0, 2 * Math.PI); ctx.fill();
    }
  }
}

// A robot: a disc in the team colour with its front flattened, the heading as a line from
// the centre ring to the front, the id beside it.
export function drawRobot(ctx, view, r, team, g, opts = {}) {
  const [px, py] = view.toPx(r.x, r.y);
  const rad = Math.max(4, g.robot_radius_m * view.scale);
  const th = r.theta ?? 0;
  const front = 0.8; // half-angle of the flat front, rad (about a real robot's dribbler opening)
  ctx.save();
  ctx.globalAlpha = opts.alpha ?? 1;
  ctx.fillStyle = team === 'blue' ? COLOURS.blue : COLOURS.yellow;
  ctx.strokeStyle = '#111'; ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.arc(px, py, rad, -th + front, -th - front + 2 * Math.PI, false);
  ctx.closePath(); ctx.fill(); ctx.stroke();
  ctx.strokeStyle = '#111'; ctx.lineWidth = Math.max(1.5, rad * 0.15);
  line(ctx, [[px + 0.45 * rad * Math.cos(th), py - 0.45 * rad * Math.sin(th)],
             [px + 0.95 * rad * Math.cos(th), py - 0.95 * rad * Math.sin(th)]]);
  if (opts.label !== false) {
    ctx.font = `bold ${Math.max(10, Math.min(16, rad))}px system-ui, sans-serif`;
    ctx.fillStyle = '#fff'; ctx.strokeStyle = '#000'; ctx.lineWidth = 3;
    const lx = px + rad * 0.9, ly = py - rad * 0.9;
    ctx.strokeText(String(r.id), lx, ly); ctx.fillText(String(r.id), lx, ly);
    if (opts.role) {
      ctx.font = '11px system-ui, sans-serif';
      ctx.strokeText(opts.role, px - rad, py + rad + 12); ctx.fillText(opts.role, px - rad, py + rad + 12);
    }
  }
  ctx.restore();
  return [px, py];
}

export function drawRaw(ctx, view, vision, g) {
  const cam = vision.camera_id ?? 0, colour = CAMERA_COLOURS[((cam % 8) + 8) % 8];
  ctx.save(); ctx.strokeStyle = colour; ctx.lineWidth = 1.5;
  const rad = Math.max(3, g.robot_radius_m * view.scale);
  for (const team of ['blue', 'yellow']) {
    for (const r of vision[team] || []) {
      const [px, py] = view.toPx(r.x, r.y);
      ctx.beginPath(); ctx.arc(px, py, rad * 1.15, 0, 2 * Math.PI); ctx.stroke();
      ctx.fillStyle = colour; ctx.font = '10px system-ui'; ctx.fillText(`c${cam}`, px - rad, py + rad + 10);
    }
  }
  for (const b of vision.balls || []) {
    const [px, py] = view.toPx(b.x, b.y);
    ctx.beginPath(); ctx.rect(px - 4, py - 4, 8, 8); ctx.stroke();
  }
  ctx.restore();
}

// The ball: its shadow on the carpet, the ball raised by its height, its velocity as an arrow
// (where it would be in 0.5 s), the height and speed as text when it flies or rolls.
export function drawBall(ctx, view, b, g) {
  const [px, py] = view.toPx(b.x, b.y);
  const rad = Math.max(3, g.ball_radius_m * view.scale);
  const z = b.z ?? 0;
  ctx.save();
  if (b.vx !== undefined && b.vx !== null && Math.hypot(b.vx, b.vy) > 0.05) {
    arrow(ctx, view, b.x, b.y, b.x + 0.5 * b.vx, b.y + 0.5 * b.vy, '#ffb36b', false);
  }
  const lift = z > g.ball_radius_m * 1.5 ? z * view.scale * 0.7 : 0;
  if (lift > 0) {
    ctx.fillStyle = 'rgba(0,0,0,0.45)';
    ctx.beginPath(); ctx.arc(px, py, rad, 0, 2 * Math.PI); ctx.fill();
  }
  ctx.fillStyle = COLOURS.ball; ctx.strokeStyle = '#000'; ctx.lineWidth = 1;
  ctx.beginPath(); ctx.arc(px, py - lift, rad * (1 + Math.min(1, z)), 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
  const speed = b.vx !== undefined && b.vx !== null ? Math.hypot(b.vx, b.vy, b.vz ?? 0) : 0;
  if (z > 0.03 || speed > 0.05) {
    ctx.font = '11px system-ui'; ctx.fillStyle = '#fff';
    ctx.fillText(`z ${z.toFixed(2)} m  ${speed.toFixed(2)} m/s`, px + rad + 4, py - lift + 12);
  }
  ctx.restore();
  return [px, py - lift];
}

// One team's AI debug: planned paths, targets with their heading, kicks (pass and shot
// choices) as arrows along the target heading, scaled by the wanted kick speed.
export function drawAi(ctx, view, dbg, positions, colour) {
  ctx.save();
  for (const r of dbg.robots || []) {
    const pos = positions.get(r.id);
    if (r.path && r.path.length > 1) {
      ctx.strokeStyle = colour; ctx.lineWidth = 1.5; ctx.setLineDash([4, 3]);
      line(ctx, r.path.map(([x, y]) => view.toPx(x, y)));
      ctx.setLineDash([]);
    }
    if (r.target && r.target.x !== null) {
      const [tx, ty] = view.toPx(r.target.x, r.target.y);
      ctx.strokeStyle = colour; ctx.lineWidth = 2;
      line(ctx, [[tx - 5, ty - 5], [tx + 5, ty + 5]]); line(ctx, [[tx - 5, ty + 5], [tx + 5, ty - 5]]);
      const th = r.target.theta ?? 0;
      line(ctx, [[tx, ty], [tx + 12 * Math.cos(th), ty - 12 * Math.sin(th)]]);
    }
    if (r.kick && pos) {
      const th = r.target?.theta ?? 0, len = Math.max(0.3, 0.3 * (r.kick_speed || 1));
      const col = /shoot|shot|goal/i.test(r.note || '') ? '#ff3b3b' : '#ffffff';
      arrow(ctx, view, pos.x, pos.y, pos.x + len * Math.cos(th), pos.y + len * Math.sin(th), col, r.kick === 2);
      const [px, py] = view.toPx(pos.x + len * Math.cos(th), pos.y + len * Math.sin(th));
      ctx.fillStyle = col; ctx.font = '11px system-ui';
      ctx.fillText(`${r.kick === 2 ? 'chip' : 'kick'} ${r.note || ''} ${(r.kick_speed || 0).toFixed(1)} m/s`, px + 4, py);
    }
  }
  ctx.restore();
}

export function drawDesignated(ctx, view, x, y) {
  const [px, py] = view.toPx(x, y);
  ctx.save(); ctx.strokeStyle = '#ff40ff'; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.arc(px, py, 0.15 * view.scale, 0, 2 * Math.PI); ctx.stroke();
  line(ctx, [[px - 8, py], [px + 8, py]]); line(ctx, [[px, py - 8], [px, py + 8]]);
  ctx.restore();
}
