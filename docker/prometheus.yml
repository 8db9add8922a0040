# Prometheus scrape config for automoma-server's /metrics endpoint.
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: automoma
    static_configs:
      - targets: ["127.0.0.1:9464"]
