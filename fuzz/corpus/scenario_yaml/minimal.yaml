name: m
track: monza
start: {section: Serraglio}
duration_s: 1
ego: ego
target: ego
vehicles:
  - {name: ego, type: quadricycle}
