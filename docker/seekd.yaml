# seekd in a container: gRPC and HTTP on every interface of the container, the database on the volume
# mounted at /var/lib/seekd, one simulated robot in the reference home 'arena' (import it with
# seekctl, see docs/deployment.md).
# The container's address is not loopback, so without TLS seekd refuses to start unless told
# otherwise: this demo image serves plain text with no access control, and compose.yaml
# publishes the port on the host's loopback only. For anything else give tls_cert and tls_key
# (mounted files), drop the next line, and create tokens (docs/security.md).
insecure_allow_anonymous: true
listen: 0.0.0.0:50051
http_listen: 0.0.0.0:8080
db: /var/lib/seekd/seekd.db
log_level: info
models_dir: /usr/share/seekd/models   # the category detector's model, in the image
robots:
  - id: sim-1
    adapter: sim
    start: [8.5, 6.5, 3.14159]   # the arena scenarios' start pose (m, m, rad)
    time_scale: 20               # 20 x faster than real time
    noise: false
    seed: 1
    objects:
      - {object: glasses, xy: [0.55, 3.65]}   # side table
      - {object: keys, xy: [7.2, 3.3]}        # bar
      - {object: remote, xy: [2.6, 1.9]}      # living room table
      - {object: cup, xy: [8.6, 1.1]}         # kitchen table
      - {object: phone, xy: [1.0, 7.5]}       # bed
      - {object: medicine, xy: [2.0, 6.3]}    # bed
