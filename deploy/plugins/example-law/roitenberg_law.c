/* Example correction-law plugin: Roitenberg's law (1.2)-(1.3), written in plain C against
 * plugin_abi.h alone, as a user would write one out of tree. With the same constants it gives
 * the same torques, bit for bit, as the built-in law `roitenberg1965` (same operations in the
 * same order), which the integration test checks. The law stands in three places on purpose
 * (here, common/laws/src/roitenberg1965.cpp and services/standalone-correction): the tests
 * require all three to match, bit for bit, so change them together.
 *
 * Parameters (correction.params): `speed_weight` (default 1): the fraction of the speed log's
 * v the law uses; 0 gives the classical speed-uncorrected compass.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gyrocosim/laws/plugin_abi.h"

typedef struct law {
  double H, Xi, K, mu, sigma, U, R, speed_weight;
} law;

static void* create(const gyrocosim_law_config* c, char* error, size_t error_size) {
  if (c->gyro_model != 0) {
    snprintf(error, error_size, "this law needs gyrosphere.model two_rotor");
    return NULL;
  }
  law* l = (law*)calloc(1, sizeof *l);
  if (!l) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  l->H = 2.0 * c->B * cos(c->epsilon);
  l->Xi = 2.0 * c->B * sin(c->epsilon);
  l->K = c->K;
  l->mu = c->mu;
  l->sigma = c->sigma;
  l->U = c->rotation_rate;
  l->R = c->radius;
  l->speed_weight = 1.0;
  for (size_t i = 0; i < c->param_count; ++i) {
    if (strcmp(c->params[i].name, "speed_weight") == 0 && c->params[i].value >= 0.0 && c->params[i].value <= 1.0) {
      l->speed_weight = c->params[i].value;
    } else {
      snprintf(error, error_size, "correction.params.%s = %g: unknown parameter or out of range (speed_weight in [0, 1])",
               c->params[i].name, c->params[i].value);
      free(l);
      return NULL;
    }
  }
  return l;
}

static int torques(void* instance, const gyrocosim_law_input* in, gyrocosim_law_torques* out, char* error,
                   size_t error_size) {
  const law* l = (const law*)instance;
  (void)error;
  (void)error_size;
  const double v = l->speed_weight == 1.0 ? in->speed : l->speed_weight * in->speed;
  const double k = l->K;
  const double v_r = v / l->R;
  const double cb = cos(in->beta), sb = sin(in->beta), sg = sin(in->gamma);
  const double cos_pa = cos(in->psi_plus_alpha), sin_pa = sin(in->psi_plus_alpha);
  const double tan_phi = tan(in->lat);
  const double u_cos = l->U * cos(in->lat), u_sin = l->U * sin(in->lat);
  const double vertical = u_sin + v_r * sin_pa * tan_phi;
  out->m_zeta = -l->H * v_r * cos_pa * cb - l->mu * k * sb;                                    /* (1.2) */
  out->m_z = -k * sg;                                                                           /* (1.2) */
  out->m_xstar = -l->H * v_r * sin_pa * sb + l->H * vertical * cb + k * sb;                    /* (1.2) */
  out->m_y1 = -l->Xi * (u_cos + v_r * sin_pa) * cb - l->Xi * vertical * sb + l->sigma * k * sg; /* (1.3) */
  return 0;
}

static void destroy(void* instance) { free(instance); }

static const gyrocosim_law_plugin kPlugin = {GYROCOSIM_LAW_ABI_VERSION, "roitenberg1965-c", create, torques, destroy};

const gyrocosim_law_plugin* gyrocosim_law_plugin_entry(void) { return &kPlugin; }
