/* Shared by usv_cyclone_bridge and usv_cyclone_reader: the participant (configuration,
 * domain), the QoS of the topic contract (docs/topics.md section 3) as Cyclone DDS C API
 * calls, and a stop signal that wakes a waitset. Nothing here uses the project's Fast DDS
 * code: these programs stand for a user writing against another vendor's DDS. */
#ifndef USV_CYCLONE_COMMON_H
#define USV_CYCLONE_COMMON_H

#include <stdbool.h>
#include <stdint.h>

#include "dds/dds.h"
#include "dds/version.h"

/* The topic names of docs/topics.md section 3. */
#define USV_TOPIC_VESSEL_STATE "usv/vessel_state"
#define USV_TOPIC_TARGET_STATE "usv/target_state"
#define USV_TOPIC_FLEET_STATE "usv/fleet_state"
#define USV_TOPIC_OBSTACLE_MAP "usv/obstacle_map"
#define USV_TOPIC_RUN_STATUS "usv/run_status"
#define USV_TOPIC_VESSEL_COMMAND "usv/vessel_command"
#define USV_TOPIC_PLANNED_PATH "usv/planned_path"
#define USV_TOPIC_ASSIGNMENT "usv/assignment"
#define USV_TOPIC_HUNT_STATUS "usv/hunt_status"

struct usv_cy_options {
  const char *program; /* for messages */
  const char *config;  /* --config FILE, or NULL */
  long domain;         /* --domain N, or -1: $USV_DDS_DOMAIN, else 0 */
};

/* Parses the shared flags --config FILE and --domain N at argv[*i]; true when it took
 * one (and advanced *i past its value). Exits 2 on a bad value. */
bool usv_cy_take_common_flag(struct usv_cy_options *o, int argc, char **argv, int *i);
/* The help text of those flags. */
const char *usv_cy_common_help(void);

/* Parses a whole number in [lo, hi] for flag `name`; exits 2 naming the flag otherwise. */
long usv_cy_parse_long(const char *program, const char *name, const char *text, long lo, long hi);
double usv_cy_parse_double(const char *program, const char *name, const char *text, double lo, double hi);

/* Creates the domain from the configuration (--config, else $CYCLONEDDS_URI, else the
 * shipped deploy/profiles/cyclone.xml) and a participant on it; says on stderr which
 * configuration and domain it uses. Exits 1 when either cannot be created. */
dds_entity_t usv_cy_create_participant(const struct usv_cy_options *o);

/* QoS of the state family (reliable, transient local) for a reader: keep_all false keeps
 * the last sample per instance, true keeps every sample (nothing lost). */
dds_qos_t *usv_cy_state_reader_qos(bool keep_all);
/* QoS of a reader of usv/vessel_command: reliable, volatile (the writers offer volatile);
 * requests neither deadline nor liveliness, so it matches any command writer. */
dds_qos_t *usv_cy_command_reader_qos(bool keep_all);
/* QoS of a command writer that the world's reader accepts: reliable, volatile, deadline
 * 200 ms, MANUAL_BY_TOPIC liveliness with a 500 ms lease. */
dds_qos_t *usv_cy_command_writer_qos(void);

/* SIGINT/SIGTERM (and SIGHUP) trigger the returned guard condition, from a thread of
 * its own (a signal handler may not call into DDS). Call before creating the participant:
 * it blocks those signals for every thread the process creates later. */
void usv_cy_block_stop_signals(void);
dds_entity_t usv_cy_stop_guard(dds_entity_t participant);
bool usv_cy_stop_requested(void);

/* Wall clock, monotonic, in ns. */
int64_t usv_cy_now_ns(void);

/* Exits 1 with a message naming the call when rc < 0. */
dds_entity_t usv_cy_check(const char *program, dds_entity_t rc, const char *what);

#endif
