/* gyrocosim correction-law plugin ABI, version 1.
 *
 * A plugin is a shared library that exports one C function:
 *
 *     const gyrocosim_law_plugin* gyrocosim_law_plugin_entry(void);
 *
 * Build it out of tree against this header alone (it needs nothing else from gyrocosim):
 *     cc -shared -fPIC -I<dir of this header> my_law.c -o libmy_law.so
 * and select it in the scenario file:
 *     correction: {law: plugin, path: ./libmy_law.so, K: 3.6, mu: 0.005, sigma: 0.04,
 *                  params: {my_gain: 1.5}}
 *
 * Contract:
 * - abi_version must equal GYROCOSIM_LAW_ABI_VERSION, or the plugin is refused.
 * - create() is called once with the run's constants; it validates its parameters and returns
 *   an instance, or NULL with a message in `error` (NUL-terminated, at most error_size bytes).
 * - torques() is called once per communication step, from one thread, in step order. It
 *   returns 0 on success, non-zero with a message in `error` on failure. Non-finite torques
 *   stop the run with an error.
 * - destroy() releases the instance. All strings passed in are valid only during the call.
 * - SI units, radians, seconds; the angle conventions of MODEL.md.
 */
#ifndef GYROCOSIM_LAWS_PLUGIN_ABI_H
#define GYROCOSIM_LAWS_PLUGIN_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GYROCOSIM_LAW_ABI_VERSION 1u
#define GYROCOSIM_LAW_PLUGIN_ENTRY "gyrocosim_law_plugin_entry"

typedef struct gyrocosim_law_param {
  const char* name;
  double value;
} gyrocosim_law_param;

/* The run's constants, as resolved from the scenario file. */
typedef struct gyrocosim_law_config {
  int gyro_model;  /* 0: two_rotor, 1: single_rotor */
  double B;        /* angular momentum of each gyro */
  double epsilon;  /* half the angle between the rotor axes at rest [rad] */
  double kappa;    /* antiparallelogram spring stiffness */
  double K, mu, sigma;
  double rotation_rate; /* U [rad/s] */
  double radius;        /* R [m] */
  const gyrocosim_law_param* params; /* correction.params, sorted by name */
  size_t param_count;
} gyrocosim_law_config;

/* What the correction computer sees at one step. */
typedef struct gyrocosim_law_input {
  double beta, gamma, psi_plus_alpha; /* measured by the platform [rad] */
  double speed;                       /* speed log [m/s] */
  double lat;                         /* latitude [rad] */
  double t;                           /* simulated time of the step [s] */
} gyrocosim_law_input;

typedef struct gyrocosim_law_torques {
  double m_zeta, m_xstar, m_z, m_y1; /* [N m] */
} gyrocosim_law_torques;

typedef struct gyrocosim_law_plugin {
  uint32_t abi_version;
  const char* name;
  void* (*create)(const gyrocosim_law_config* config, char* error, size_t error_size);
  int (*torques)(void* instance, const gyrocosim_law_input* input, gyrocosim_law_torques* output,
                 char* error, size_t error_size);
  void (*destroy)(void* instance);
} gyrocosim_law_plugin;

typedef const gyrocosim_law_plugin* (*gyrocosim_law_plugin_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* GYROCOSIM_LAWS_PLUGIN_ABI_H */
