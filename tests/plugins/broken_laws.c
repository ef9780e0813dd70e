/* Deliberately broken law plugins for the loader's tests; one library per -D variant. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "gyrocosim/laws/plugin_abi.h"

#ifndef REFUSE_CONFIG
static int dummy;
#endif

static void* create(const gyrocosim_law_config* c, char* error, size_t error_size) {
  (void)c;
#ifdef REFUSE_CONFIG
  snprintf(error, error_size, "gain 'g' is missing");
  return NULL;
#else
  (void)error;
  (void)error_size;
  return &dummy;
#endif
}

static int torques(void* instance, const gyrocosim_law_input* in, gyrocosim_law_torques* out, char* error,
                   size_t error_size) {
  (void)instance;
  (void)error;
  (void)error_size;
  out->m_zeta = out->m_xstar = out->m_z = out->m_y1 = 0.0;
#ifdef NAN_TORQUE
  if (in->t >= 1.0) out->m_xstar = NAN;
#elif defined(FAIL_CALL)
  if (in->t >= 1.0) {
    snprintf(error, error_size, "sensor bus timeout");
    return 3;
  }
#else
  (void)in;
#endif
  return 0;
}

static void destroy(void* instance) { (void)instance; }

#ifdef WRONG_ABI
static const gyrocosim_law_plugin kPlugin = {GYROCOSIM_LAW_ABI_VERSION + 1, "wrong-abi", create, torques, destroy};
#else
static const gyrocosim_law_plugin kPlugin = {GYROCOSIM_LAW_ABI_VERSION, "broken", create, torques, destroy};
#endif

#ifndef NO_ENTRY
const gyrocosim_law_plugin* gyrocosim_law_plugin_entry(void) { return &kPlugin; }
#else
const gyrocosim_law_plugin* not_the_entry(void) { return &kPlugin; }
#endif
