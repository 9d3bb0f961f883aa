# One full lap of Monza from the Parabolica exit: the ego follows the van all the way round,
# through both chicanes, the Lesmos, Ascari and Parabolica (speeds capped by curvature).
name: full_lap
track: monza
start: {s_m: 0}
duration_s: 330
step_s: 0.05
seed: 14
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 1, speed_mps: 15}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}
  - name: van
    type: van
    start: {offset_m: 30, lane: 1, speed_mps: 15}
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 20}
