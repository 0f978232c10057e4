#define _XOPEN_SOURCE 700
#include "cyclone_common.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef USV_CYCLONE_DEFAULT_CONFIG
#error "USV_CYCLONE_DEFAULT_CONFIG (the path of deploy/profiles/cyclone.xml) must be defined"
#endif

/* The highest domain id whose ports fit the RTPS port formula (as run.sh --domain). */
#define USV_MAX_DOMAIN 232

long usv_cy_parse_long(const char *program, const char *name, const char *text, long lo, long hi) {
  char *end = NULL;
  errno = 0;
  const long value = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < lo || value > hi) {
    fprintf(stderr, "%s: %s must be a whole number in [%ld, %ld], got '%s'\n", program, name, lo, hi, text);
    exit(2);
  }
  return value;
}

double usv_cy_parse_double(const char *program, const char *name, const char *text, double lo, double hi) {
  char *end = NULL;
  errno = 0;
  const double value = strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || !isfinite(value) || value < lo || value > hi) {
    fprintf(stderr, "%s: %s must be a number in [%g, %g], got '%s'\n", program, name, lo, hi, text);
    exit(2);
  }
  return value;
}

bool usv_cy_take_common_flag(struct usv_cy_options *o, int argc, char **argv, int *i) {
  const char *flag = argv[*i];
  if (strcmp(flag, "--config") != 0 && strcmp(flag, "--domain") != 0) return false;
  if (*i + 1 >= argc) {
    fprintf(stderr, "%s: %s needs a value\n", o->program, flag);
    exit(2);
  }
  const char *value = argv[++*i];
  if (strcmp(flag, "--config") == 0) {
    o->config = value;
  } else {
    o->domain = usv_cy_parse_long(o->program, "--domain", value, 0, USV_MAX_DOMAIN);
  }
  return true;
}

const char *usv_cy_common_help(void) {
  return "  --config FILE   Cyclone DDS configuration (default: $CYCLONEDDS_URI if set, else\n"
         "                  " USV_CYCLONE_DEFAULT_CONFIG
         ")\n"
         "  --domain N      DDS domain id, 0..232 (default: $USV_DDS_DOMAIN, else 0)\n";
}

static long domain_of(const struct usv_cy_options *o) {
  if (o->domain >= 0) return o->domain;
  const char *env = getenv("USV_DDS_DOMAIN");
  if (env != NULL && *env != '\0') return usv_cy_parse_long(o->program, "USV_DDS_DOMAIN", env, 0, USV_MAX_DOMAIN);
  return 0;
}

dds_entity_t usv_cy_check(const char *program, dds_entity_t rc, const char *what) {
  if (rc < 0) {
    fprintf(stderr, "%s: %s failed: %s\n", program, what, dds_strretcode(rc));
    exit(1);
  }
  return rc;
}

dds_entity_t usv_cy_create_participant(const struct usv_cy_options *o) {
  const long domain = domain_of(o);
  const char *env = getenv("CYCLONEDDS_URI");
  char config[PATH_MAX + 16];
  if (o->config != NULL) {
    char absolute[PATH_MAX];
    if (realpath(o->config, absolute) == NULL) {
      fprintf(stderr, "%s: --config %s: %s\n", o->program, o->config, strerror(errno));
      exit(2);
    }
    snprintf(config, sizeof config, "file://%s", absolute);
  } else if (env != NULL && *env != '\0') {
    snprintf(config, sizeof config, "%s", env);
  } else {
    snprintf(config, sizeof config, "file://%s", USV_CYCLONE_DEFAULT_CONFIG);
  }
  fprintf(stderr, "%s: Cyclone DDS %s, domain %ld, configuration %s\n", o->program, DDS_VERSION, domain, config);
  /* An explicit domain: $CYCLONEDDS_URI is then not read behind our back. */
  const dds_entity_t d = dds_create_domain((dds_domainid_t)domain, config);
  if (d < 0) {
    fprintf(stderr, "%s: cannot create domain %ld from %s: %s (Cyclone's own message is above)\n", o->program, domain,
            config, dds_strretcode(d));
    exit(1);
  }
  const dds_entity_t p = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (p < 0) {
    fprintf(stderr, "%s: cannot create a participant on domain %ld: %s (Cyclone's own message is above)\n", o->program,
            domain, dds_strretcode(p));
    exit(1);
  }
  return p;
}

static dds_qos_t *reliable_qos(bool keep_all) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  if (keep_all) {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  }
  /* The IDL's types are @final: plain XCDR1, what Fast DDS sends. */
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

dds_qos_t *usv_cy_state_reader_qos(bool keep_all) {
  dds_qos_t *q = reliable_qos(keep_all);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

dds_qos_t *usv_cy_command_reader_qos(bool keep_all) {
  dds_qos_t *q = reliable_qos(keep_all);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

dds_qos_t *usv_cy_command_writer_qos(void) {
  dds_qos_t *q = reliable_qos(false);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(q, DDS_MSECS(200));
  dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_TOPIC, DDS_MSECS(500));
  return q;
}

static atomic_bool stop_requested = false;
static atomic_int stop_guard = 0;
static sigset_t stop_signals;

void usv_cy_block_stop_signals(void) {
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &stop_signals, NULL);
}

static void *wait_for_stop_signal(void *unused) {
  (void)unused;
  int signal_number = 0;
  if (sigwait(&stop_signals, &signal_number) == 0) {
    atomic_store(&stop_requested, true);
    const dds_entity_t guard = atomic_load(&stop_guard);
    if (guard > 0) dds_set_guardcondition(guard, true);
  }
  return NULL;
}

dds_entity_t usv_cy_stop_guard(dds_entity_t participant) {
  const dds_entity_t guard =
      usv_cy_check("usv_cyclone", dds_create_guardcondition(participant), "dds_create_guardcondition");
  atomic_store(&stop_guard, guard);
  pthread_t thread;
  if (pthread_create(&thread, NULL, wait_for_stop_signal, NULL) != 0) {
    fprintf(stderr, "usv_cyclone: cannot start the signal thread\n");
    exit(1);
  }
  pthread_detach(thread);
  return guard;
}

bool usv_cy_stop_requested(void) { return atomic_load(&stop_requested); }

int64_t usv_cy_now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}
