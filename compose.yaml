# BopBop with `docker compose up -d`: the image built from this folder on port 8080, the presets
# in a named volume, restarted unless stopped; the image's HEALTHCHECK applies. docs/deploy.md.
services:
  bopbop:
    build: .
    image: bopbop
    ports:
      - "8080:8080"
    volumes:
      - bopbop-data:/data
    environment:
      - BOPBOP_TOKEN  # from the shell or .env when set there: PUT, POST and DELETE then need it
    restart: unless-stopped
volumes:
  bopbop-data:
