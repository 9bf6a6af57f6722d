listen: 127.0.0.1:0
db: /tmp/x.db
db_max_mb: 64
robots:
  - id: mock
    adapter: mock
