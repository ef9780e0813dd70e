# Sourced: the members of a run's loop, listed once for the scripts (deploy/run.sh,
# deploy/bench.sh, deploy/security/make-certs.sh, tests/integration/lib.sh). Each role has
# its launch script deploy/launch/<role>.sh, its program gyro-<role>, its identity
# <security dir>/<role>/ and its unit deploy/systemd/gyrocosim-<role>@.service.
# The order is the one the scripts start them in (any order works: the services wait for
# each other up to cosim.peer_timeout).
# shellcheck disable=SC2034 # used by the scripts that source this file
GYROCOSIM_ROLES=(logger plant correction trajectory)
