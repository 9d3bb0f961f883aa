# The van drives alongside the ego in the left lane down the Serraglio straight.
name: side_by_side
track: monza
start: {section: Serraglio, offset_m: 30}
duration_s: 30
step_s: 0.05
seed: 15
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 14}
    behaviours:
      - {at: {t_s: 0}, do: cruise, speed_mps: 14}
  - name: van
    type: van
    start: {offset_m: -15, lane: 1, speed_mps: 14}
    behaviours:
      - {at: {t_s: 0}, do: side_by_side, target: ego, side: left}
