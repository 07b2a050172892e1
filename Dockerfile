# syntax=docker/dockerfile:1
FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock ./
COPY crates ./crates
COPY src ./src
COPY benches ./benches
COPY vehicles ./vehicles
COPY static ./static
RUN cargo build --release --locked

FROM debian:bookworm-slim
COPY --from=build /src/target/release/accel-profiles /usr/local/bin/accel-profiles
# The development tables' cars join the catalogue at start, each table beside its licence.
COPY vehicles/*.csv vehicles/LICENSE-* /usr/share/accel-profiles/vehicles/
RUN useradd --system --no-create-home --uid 10001 accel
USER 10001
ENV ACCEL_BIND=0.0.0.0:8080 ACCEL_LOG_FORMAT=json ACCEL_TABLES=/usr/share/accel-profiles/vehicles
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --retries=3 CMD ["/usr/local/bin/accel-profiles", "--probe"]
ENTRYPOINT ["/usr/local/bin/accel-profiles"]
