# The embedded default: seekd with a SQLite file and one simulated robot in the reference home.
listen: 127.0.0.1:50051
http_listen: 127.0.0.1:8080   # the caregiver app and the JSON API (docs/web.md)
db: var/seekd.db
log_level: info
# The local demo: callers without a token are admin. seekd allows that on a loopback address
# only; see docs/security.md before listening on any other.
anonymous: admin
robots:
  - id: sim-1
    adapter: sim
    start: [8.5, 6.5, 3.14159]   # the arena scenarios' start pose (m, m, rad)
    time_scale: 20               # 20 x faster than real time, so that a person can watch
    noise: false                 # true: localisation drift and loss, detector misses
    seed: 1
    # Where the objects really are (ground truth), one per location, from the arena scenarios.
    objects:
      - {object: glasses, xy: [0.55, 3.65]}   # side table
      - {object: keys, xy: [7.2, 3.3]}        # bar
      - {object: remote, xy: [2.6, 1.9]}      # living room table
      - {object: cup, xy: [8.6, 1.1]}         # kitchen table
      - {object: phone, xy: [1.0, 7.5]}       # bed
      - {object: medicine, xy: [2.0, 6.3]}    # bed
