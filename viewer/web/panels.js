// The side panels: referee state and game events, robot feedback, the AI's plays, stream stats.
const COMMANDS = {
  0: 'HALT', 1: 'STOP', 2: 'NORMAL_START', 3: 'FORCE_START', 4: 'PREPARE_KICKOFF_YELLOW',
  5: 'PREPARE_KICKOFF_BLUE', 6: 'PREPARE_PENALTY_YELLOW', 7: 'PREPARE_PENALTY_BLUE',
  8: 'DIRECT_FREE_YELLOW', 9: 'DIRECT_FREE_BLUE', 10: 'INDIRECT_FREE_YELLOW', 11: 'INDIRECT_FREE_BLUE',
  12: 'TIMEOUT_YELLOW', 13: 'TIMEOUT_BLUE', 14: 'GOAL_YELLOW', 15: 'GOAL_BLUE',
  16: 'BALL_PLACEMENT_YELLOW', 17: 'BALL_PLACEMENT_BLUE',
};
const STAGES = {
  0: 'FIRST_HALF_PRE', 1: 'FIRST_HALF', 2: 'HALF_TIME', 3: 'SECOND_HALF_PRE', 4: 'SECOND_HALF',
  5: 'EXTRA_TIME_BREAK', 6: 'EXTRA_FIRST_HALF_PRE', 7: 'EXTRA_FIRST_HALF', 8: 'EXTRA_HALF_TIME',
  9: 'EXTRA_SECOND_HALF_PRE', 10: 'EXTRA_SECOND_HALF', 11: 'PENALTY_SHOOTOUT_BREAK', 12: 'PENALTY_SHOOTOUT',
  13: 'POST_GAME',
};
// lcm_types/game_event_t.lcm TYPE_* (the league's GameEvent.Type numbering)
const EVENT_TYPES = {
  0: 'UNKNOWN', 2: 'NO_PROGRESS_IN_GAME', 3: 'PLACEMENT_FAILED', 5: 'PLACEMENT_SUCCEEDED',
  6: 'BALL_LEFT_FIELD_TOUCH_LINE', 7: 'BALL_LEFT_FIELD_GOAL_LINE', 8: 'GOAL', 11: 'AIMLESS_KICK',
  13: 'KEEPER_HELD_BALL', 14: 'ATTACKER_DOUBLE_TOUCHED_BALL', 15: 'ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA',
  17: 'BOT_DRIBBLED_BALL_TOO_FAR', 18: 'BOT_KICKED_BALL_TOO_FAST', 19: 'ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA',
  20: 'BOT_INTERFERED_PLACEMENT', 21: 'BOT_CRASH_DRAWN', 22: 'BOT_CRASH_UNIQUE', 24: 'BOT_PUSHED_BOT',
  26: 'BOT_HELD_BALL_DELIBERATELY', 27: 'BOT_TIPPED_OVER', 28: 'BOT_TOO_FAST_IN_STOP',
  29: 'DEFENDER_TOO_CLOSE_TO_KICK_POINT', 31: 'DEFENDER_IN_DEFENSE_AREA', 32: 'MULTIPLE_CARDS',
  34: 'MULTIPLE_FOULS', 35: 'UNSPORTING_BEHAVIOR_MINOR', 36: 'UNSPORTING_BEHAVIOR_MAJOR', 37: 'BOT_SUBSTITUTION',
  38: 'TOO_MANY_ROBOTS', 39: 'POSSIBLE_GOAL', 41: 'BOUNDARY_CROSSING', 42: 'INVALID_GOAL',
  43: 'PENALTY_KICK_FAILED', 44: 'CHALLENGE_FLAG', 45: 'EMERGENCY_STOP', 46: 'CHALLENGE_FLAG_HANDLED',
  47: 'BOT_DROPPED_PARTS', 48: 'EXCESSIVE_BOT_SUBSTITUTION',
};
export const eventTypeName = (t) => (typeof t === 'number' ? EVENT_TYPES[t] ?? `type ${t}` : String(t));
// docs/radio_protocol.md, fault bits
export const FAULTS = ['COMMAND_TIMEOUT', 'BATTERY_LOW', 'OVERCURRENT', 'HALL', 'ENCODER', 'WHEEL_STALL',
  'TICK_OVERRUN', 'WATCHDOG', 'KICKER_LINK', 'KICKER', 'DRIBBLER'];

const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));
const mmss = (us) => {
  if (us === undefined || us === null) return '–';
  const s = Math.round(us / 1e6), sign = s < 0 ? '-' : '';
  return `${sign}${Math.floor(Math.abs(s) / 60)}:${String(Math.abs(s) % 60).padStart(2, '0')}`;
};
export const commandName = (c) => COMMANDS[c] ?? `command ${c}`;
export const stageName = (s) => STAGES[s] ?? `stage ${s}`;
export function faultNames(flags) {
  const out = [];
  for (let i = 0; i < 16; ++i) if (flags & (1 << i)) out.push(FAULTS[i] ?? `bit ${i}`);
  return out;
}

const KNOWN_REFEREE = new Set(['utime', 'stage', 'stage_time_left_us', 'command', 'command_counter',
  'command_timestamp', 'yellow', 'blue', 'has_designated_position', 'designated_x_mm', 'designated_y_mm',
  'blue_team_on_positive_half', 'next_command', 'has_next_command', 'current_action_time_remaining_us',
  'action_time_remaining_us', 'game_events', 'n_game_events', 'status_message']);

function teamCell(t, cls) {
  if (!t) return '<td>–</td>';
  const cards = [];
  for (let i = 0; i < (t.yellow_cards || 0); ++i) cards.push('<span class="card ycard" title="yellow card"></span>');
  for (let i = 0; i < (t.red_cards || 0); ++i) cards.push('<span class="card rcard" title="red card"></span>');
  const times = (t.yellow_card_times_us || []).map(mmss).join(' ');
  const fouls = t.foul_counter ?? t.fouls;
  return `<td class="${cls}">${esc(t.name || cls)}<br>${cards.join('') || 'no cards'}${times ? ` (${times})` : ''}` +
    `<br>timeouts ${t.timeouts ?? '–'} (${mmss(t.timeout_time_us)})<br>goalie ${t.goalie ?? '–'}` +
    `${fouls !== undefined ? `<br>fouls ${fouls}` : ''}` +
    `${t.max_allowed_bots !== undefined ? `<br>max robots ${t.max_allowed_bots}` : ''}` +
    `${t.max_allowed_robots !== undefined ? `<br>max robots ${t.max_allowed_robots}` : ''}</td>`;
}

export function renderReferee(el, ref) {
  if (!ref) { el.innerHTML = 'no referee message'; return; }
  const b = ref.blue || {}, y = ref.yellow || {};
  const extra = Object.keys(ref).filter((k) => !KNOWN_REFEREE.has(k))
    .map((k) => `<div class="dim">${esc(k)}: ${esc(JSON.stringify(ref[k]))}</div>`).join('');
  const next = ref.next_command !== undefined && ref.has_next_command !== false
    ? `<div>next: ${esc(commandName(ref.next_command))}</div>` : '';
  const action = ref.current_action_time_remaining_us ?? ref.action_time_remaining_us;
  el.innerHTML =
    `<div class="score"><span class="blue">${b.score ?? 0}</span> : <span class="yellow">${y.score ?? 0}</span></div>` +
    `<div>${esc(stageName(ref.stage))} · ${mmss(ref.stage_time_left_us)} left</div>` +
    `<div><b>${esc(commandName(ref.command))}</b> <span class="dim">#${ref.command_counter}</span></div>` + next +
    (action !== undefined && ref.has_next_command !== false ? `<div>action time left ${mmss(action)}</div>` : '') +
    (ref.status_message ? `<div class="warn">${esc(ref.status_message)}</div>` : '') +
    (ref.has_designated_position
      ? `<div>designated (${(ref.designated_x_mm / 1000).toFixed(2)}, ${(ref.designated_y_mm / 1000).toFixed(2)}) m</div>`
      : '') +
    `<div class="dim">blue on ${ref.blue_team_on_positive_half ? '+x' : '−x'} half</div>` +
    `<table><tr>${teamCell(b, 'blue')}${teamCell(y, 'yellow')}</tr></table>` + extra;
}

function eventText(e, t0) {
  if (typeof e !== 'object' || e === null) return esc(String(e));
  const type = e.type_name ?? (e.type !== undefined ? eventTypeName(e.type) : (e.kind ?? e.name ?? 'event'));
  const team = e.by_team ?? e.team;
  const teamName = team === 0 ? 'blue' : team === 1 ? 'yellow' : (typeof team === 'string' ? team : '');
  const robot = e.robot_id ?? e.by_bot;
  const located = e.has_location !== false;
  const x = located ? (e.location_x ?? e.x_m ?? (e.x_mm !== undefined ? e.x_mm / 1000 : e.x)) : undefined;
  const y = located ? (e.location_y ?? e.y_m ?? (e.y_mm !== undefined ? e.y_mm / 1000 : e.y)) : undefined;
  const t = e.t_s ?? (e.utime !== undefined ? (e.utime - t0) / 1e6 : undefined);
  return `${t !== undefined ? `<span class="dim">${Number(t).toFixed(1)} s</span> ` : ''}<b>${esc(type)}</b>` +
    `${teamName ? ` <span class="${esc(teamName)}">${esc(teamName)}</span>` : ''}` +
    `${robot !== undefined && robot >= 0 ? ` #${robot}` : ''}` +
    `${x !== undefined && x !== null ? ` at (${Number(x).toFixed(2)}, ${Number(y).toFixed(2)})` : ''}` +
    `${e.victim_bot !== undefined && e.victim_bot >= 0 ? ` on #${e.victim_bot}` : ''}` +
    `${e.message || e.text ? ` – ${esc(e.message || e.text)}` : ''}` +
    `${e.description ? ` <span class="dim">${esc(e.description)}</span>` : ''}`;
}

// t0: the log's first time stamp (us), so that times read as in the time slider.
export function renderEvents(el, events, t0 = 0) {
  el.innerHTML = events.length ? events.map((e) => `<li>${eventText(e, t0)}</li>`).join('') : '<li class="dim">none</li>';
}

export function renderFeedback(el, feedback) {
  if (!feedback.length) { el.innerHTML = 'no feedback'; return; }
  feedback.sort((a, b) => a.team - b.team || a.id - b.id);
  el.innerHTML = '<table><tr><th></th><th>batt</th><th>cap</th><th>ball</th><th>faults</th></tr>' +
    feedback.map((f) => {
      const faults = faultNames(f.fault_flags || 0);
      return `<tr><td class="${f.team === 0 ? 'blue' : 'yellow'}">${f.team === 0 ? 'B' : 'Y'}${f.id}</td>` +
        `<td>${(f.battery_v ?? 0).toFixed(1)} V</td><td>${(f.capacitor_v ?? 0).toFixed(0)} V</td>` +
        `<td>${f.ball_in_beam ? '●' : '○'}</td><td class="${faults.length ? 'warn' : 'dim'}">${esc(faults.join(' ') || 'ok')}</td></tr>`;
    }).join('') + '</table>';
}

export function renderAi(el, dbgs) {
  if (!dbgs.length) { el.innerHTML = 'no AI debug'; return; }
  el.innerHTML = dbgs.map((d) => {
    const team = d.team === 0 ? 'blue' : 'yellow';
    return `<div class="${team}">${team}: ${esc(d.play)}${d.ours ? ' (ours)' : ''} <span class="dim">${((d.frame_time_us || 0) / 1000).toFixed(1)} ms</span></div>` +
      '<table>' + (d.robots || []).map((r) => `<tr><td>${r.id}</td><td>${esc(r.role)}</td><td>${esc(r.note)}</td><td class="dim">${esc(r.planner)}</td></tr>`).join('') + '</table>';
  }).join('');
}

export function renderStats(el, stats, mode) {
  el.innerHTML = `<div class="dim">${esc(mode)}</div>` +
    Object.entries(stats || {}).map(([k, v]) => `<div>${esc(k.replace(/_/g, ' '))}: ${esc(v)}</div>`).join('');
}
