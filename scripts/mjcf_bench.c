/* MuJoCo's mj_kinematics timed on an MJCF file, the C side of
 * scripts/mjcf_bench: the median and fastest nanoseconds per call over RUNS
 * runs of CALLS calls, each call on one of 1024 random qpos rows (hinges and
 * slides uniform in their range, or in [-pi, pi) and [-1, 1) when
 * unlimited; quaternions uniform on the sphere) copied into d->qpos first,
 * as a user evaluating configurations one by one does.
 *
 * Usage: mjcf_bench FILE [RUNS [CALLS]]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

static double now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}

static unsigned long long state = 0x9e3779b97f4a7c15ULL;
static double uniform(void) {
  state ^= state << 13;
  state ^= state >> 7;
  state ^= state << 17;
  return (state >> 11) * (1.0 / 9007199254740992.0);
}
static double normal(void) {
  double u1 = 1.0 - uniform(), u2 = uniform();
  return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
static int by_value(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}
static void unit_quat(double* q) {
  double n = 0;
  for (int k = 0; k < 4; k++) {
    q[k] = normal();
    n += q[k] * q[k];
  }
  n = sqrt(n);
  for (int k = 0; k < 4; k++) q[k] /= n;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: mjcf_bench FILE [RUNS [CALLS]]\n");
    return 2;
  }
  char error[1000] = "";
  mjModel* m = mj_loadXML(argv[1], NULL, error, sizeof error);
  if (!m) {
    fprintf(stderr, "%s: %s\n", argv[1], error);
    return 2;
  }
  mjData* d = mj_makeData(m);
  int runs = argc > 2 ? atoi(argv[2]) : 31;
  int calls = argc > 3 ? atoi(argv[3]) : 10000;
  const int rows = 1024;
  int nq = m->nq;
  double* qs = malloc(sizeof(double) * rows * (nq > 0 ? nq : 1));
  for (int r = 0; r < rows; r++) {
    double* q = qs + r * nq;
    memcpy(q, m->qpos0, sizeof(double) * nq);
    for (int j = 0; j < m->njnt; j++) {
      int a = m->jnt_qposadr[j];
      switch (m->jnt_type[j]) {
        case mjJNT_FREE:
          for (int k = 0; k < 3; k++) q[a + k] = 2 * uniform() - 1;
          unit_quat(q + a + 3);
          break;
        case mjJNT_BALL:
          unit_quat(q + a);
          break;
        default: {
          double lo = -M_PI, hi = M_PI;
          if (m->jnt_limited[j]) {
            lo = m->jnt_range[2 * j];
            hi = m->jnt_range[2 * j + 1];
          } else if (m->jnt_type[j] == mjJNT_SLIDE) {
            lo = -1;
            hi = 1;
          }
          q[a] = lo + (hi - lo) * uniform();
        }
      }
    }
  }
  double* t = malloc(sizeof(double) * runs);
  for (int i = 0; i < calls; i++) {  // warm up
    memcpy(d->qpos, qs + (i & (rows - 1)) * nq, sizeof(double) * nq);
    mj_kinematics(m, d);
  }
  for (int r = 0; r < runs; r++) {
    double t0 = now_ns();
    for (int i = 0; i < calls; i++) {
      memcpy(d->qpos, qs + (i & (rows - 1)) * nq, sizeof(double) * nq);
      mj_kinematics(m, d);
    }
    t[r] = (now_ns() - t0) / calls;
  }
  qsort(t, runs, sizeof(double), by_value);
  printf("mj_kinematics %s: %d bodies, %d sites, %d geoms, nq %d: median %.1f ns, fastest %.1f ns per call (MuJoCo %s)\n",
         argv[1], m->nbody, m->nsite, m->ngeom, nq, t[runs / 2], t[0], mj_versionString());
  mj_deleteData(d);
  mj_deleteModel(m);
  free(qs);
  free(t);
  return 0;
}
