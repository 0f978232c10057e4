/* usv_cyclone_reader: subscribes with Cyclone DDS (C API, types from idl/usv.idl by idlc)
 * to every topic of docs/topics.md and writes every sample it receives as one JSON line:
 *   {"topic":"usv/vessel_state","sample":{"vessel_id":2,"tick":7,"x_m":...}}
 * Doubles are written with 17 significant digits (and non-finite ones as the strings "nan",
 * "inf", "-inf"), so that a reader of the file gets back exactly the double that was sent:
 * tests/tools/cyclone/compare_run_db.py checks them against run.db bit for bit.
 * Readers are reliable and keep every sample (KEEP_ALL): nothing is overwritten, a slow
 * reader slows the writers down instead. States, assignments, status, paths and the map are
 * transient local (a late start still gets the writers' history), commands volatile.
 * Prints "ready" on stdout once its readers exist, and a JSON summary line (samples per
 * topic) on stdout at the end. Ends --linger-s after the world's final run status
 * (finished = true), on SIGINT/SIGTERM, or after --max-wall-s (exit 1). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cyclone_common.h"
#include "usv.h"

static const char *const kProgram = "usv_cyclone_reader";
#define TAKE_BATCH 64

enum topic_index {
  T_VESSEL_STATE,
  T_TARGET_STATE,
  T_FLEET_STATE,
  T_OBSTACLE_MAP,
  T_RUN_STATUS,
  T_VESSEL_COMMAND,
  T_PLANNED_PATH,
  T_ASSIGNMENT,
  T_HUNT_STATUS,
  T_COUNT
};

struct topic_info {
  const char *name;
  const dds_topic_descriptor_t *descriptor;
  bool is_command;
};

static const struct topic_info kTopics[T_COUNT] = {
    [T_VESSEL_STATE] = {USV_TOPIC_VESSEL_STATE, &usv_msg_VesselState_desc, false},
    [T_TARGET_STATE] = {USV_TOPIC_TARGET_STATE, &usv_msg_TargetState_desc, false},
    [T_FLEET_STATE] = {USV_TOPIC_FLEET_STATE, &usv_msg_FleetState_desc, false},
    [T_OBSTACLE_MAP] = {USV_TOPIC_OBSTACLE_MAP, &usv_msg_ObstacleMap_desc, false},
    [T_RUN_STATUS] = {USV_TOPIC_RUN_STATUS, &usv_msg_RunStatus_desc, false},
    [T_VESSEL_COMMAND] = {USV_TOPIC_VESSEL_COMMAND, &usv_msg_VesselCommand_desc, true},
    [T_PLANNED_PATH] = {USV_TOPIC_PLANNED_PATH, &usv_msg_PlannedPath_desc, false},
    [T_ASSIGNMENT] = {USV_TOPIC_ASSIGNMENT, &usv_msg_Assignment_desc, false},
    [T_HUNT_STATUS] = {USV_TOPIC_HUNT_STATUS, &usv_msg_HuntStatus_desc, false},
};

/* ---- JSON writing -------------------------------------------------------------------- */

static FILE *out;

static void j_double(const char *key, double v) {
  if (isnan(v)) {
    fprintf(out, "\"%s\":\"nan\"", key);
  } else if (isinf(v)) {
    fprintf(out, "\"%s\":\"%s\"", key, v > 0 ? "inf" : "-inf");
  } else {
    fprintf(out, "\"%s\":%.17g", key, v);
  }
}
static void j_u64(const char *key, uint64_t v) { fprintf(out, "\"%s\":%llu", key, (unsigned long long)v); }
static void j_i64(const char *key, int64_t v) { fprintf(out, "\"%s\":%lld", key, (long long)v); }
static void j_bool(const char *key, bool v) { fprintf(out, "\"%s\":%s", key, v ? "true" : "false"); }
static void j_string(const char *key, const char *s) {
  fprintf(out, "\"%s\":\"", key);
  for (const unsigned char *p = (const unsigned char *)s; *p != '\0'; ++p) {
    if (*p == '"' || *p == '\\') {
      fprintf(out, "\\%c", *p);
    } else if (*p < 0x20) {
      fprintf(out, "\\u%04x", *p);
    } else {
      fputc(*p, out);
    }
  }
  fputc('"', out);
}
static void comma(void) { fputc(',', out); }

static void j_point(const char *key, const usv_msg_Point2 *p) {
  fprintf(out, "\"%s\":{", key);
  j_double("x_m", p->x_m);
  comma();
  j_double("y_m", p->y_m);
  fputc('}', out);
}

static void j_points(const char *key, const dds_sequence_usv_msg_Point2 *s) {
  fprintf(out, "\"%s\":[", key);
  for (uint32_t i = 0; i < s->_length; ++i) {
    if (i > 0) comma();
    fputc('[', out);
    /* Same 17-digit form as every other double. */
    fprintf(out, "%.17g,%.17g", s->_buffer[i].x_m, s->_buffer[i].y_m);
    fputc(']', out);
  }
  fputc(']', out);
}

static void vessel_state(const usv_msg_VesselState *s) {
  fputc('{', out);
  j_u64("vessel_id", s->vessel_id);
  comma();
  j_i64("sim_time_ns", s->sim_time_ns);
  comma();
  j_u64("tick", s->tick);
  comma();
  j_double("x_m", s->x_m);
  comma();
  j_double("y_m", s->y_m);
  comma();
  j_double("heading_rad", s->heading_rad);
  comma();
  j_double("surge_mps", s->surge_mps);
  comma();
  j_double("sway_mps", s->sway_mps);
  comma();
  j_double("yaw_rate_radps", s->yaw_rate_radps);
  comma();
  j_i64("status", s->status);
  fputc('}', out);
}

static void target_state(const usv_msg_TargetState *s) {
  fputc('{', out);
  j_i64("sim_time_ns", s->sim_time_ns);
  comma();
  j_u64("tick", s->tick);
  comma();
  j_double("x_m", s->x_m);
  comma();
  j_double("y_m", s->y_m);
  comma();
  j_double("heading_rad", s->heading_rad);
  comma();
  j_double("surge_mps", s->surge_mps);
  comma();
  j_double("sway_mps", s->sway_mps);
  comma();
  j_double("yaw_rate_radps", s->yaw_rate_radps);
  comma();
  j_i64("behaviour", s->behaviour);
  comma();
  j_bool("evading", s->evading);
  fputc('}', out);
}

static void run_status(const usv_msg_RunStatus *s) {
  fputc('{', out);
  j_i64("sim_time_ns", s->sim_time_ns);
  comma();
  j_u64("tick", s->tick);
  comma();
  j_i64("outcome", s->outcome);
  comma();
  j_double("capture_time_s", s->capture_time_s);
  comma();
  j_u64("collisions", s->collisions);
  comma();
  j_u64("active_vessels", s->active_vessels);
  comma();
  j_u64("lost_vessels", s->lost_vessels);
  comma();
  j_u64("rejected_commands", s->rejected_commands);
  comma();
  j_double("min_vessel_target_distance_m", s->min_vessel_target_distance_m);
  comma();
  j_bool("finished", s->finished);
  fputc('}', out);
}

static void fleet_state(const usv_msg_FleetState *s) {
  fputc('{', out);
  j_u64("tick", s->tick);
  comma();
  j_i64("sim_time_ns", s->sim_time_ns);
  comma();
  fprintf(out, "\"vessels\":[");
  for (uint32_t i = 0; i < s->vessels._length; ++i) {
    if (i > 0) comma();
    vessel_state(&s->vessels._buffer[i]);
  }
  fprintf(out, "],\"target\":");
  target_state(&s->target);
  fprintf(out, ",\"status\":");
  run_status(&s->status);
  fputc('}', out);
}

static void shapes(const char *key, const dds_sequence_usv_msg_ObstacleShape *s) {
  fprintf(out, "\"%s\":[", key);
  for (uint32_t i = 0; i < s->_length; ++i) {
    const usv_msg_ObstacleShape *o = &s->_buffer[i];
    if (i > 0) comma();
    fputc('{', out);
    j_string("name", o->name);
    comma();
    j_bool("is_circle", o->is_circle);
    comma();
    j_points("vertices", &o->vertices);
    comma();
    j_point("centre", &o->centre);
    comma();
    j_double("radius_m", o->radius_m);
    comma();
    j_double("inflation_m", o->inflation_m);
    fputc('}', out);
  }
  fputc(']', out);
}

static void obstacle_map(const usv_msg_ObstacleMap *m) {
  fputc('{', out);
  j_string("scenario_name", m->scenario_name);
  comma();
  j_point("bounds_min", &m->bounds_min);
  comma();
  j_point("bounds_max", &m->bounds_max);
  comma();
  j_double("expansion_coefficient", m->expansion_coefficient);
  comma();
  j_double("safety_margin_m", m->safety_margin_m);
  comma();
  shapes("true_obstacles", &m->true_obstacles);
  comma();
  shapes("planning_obstacles", &m->planning_obstacles);
  fputc('}', out);
}

static void vessel_command(const usv_msg_VesselCommand *c) {
  fputc('{', out);
  j_u64("vessel_id", c->vessel_id);
  comma();
  j_u64("tick", c->tick);
  comma();
  j_i64("mode", c->mode);
  comma();
  j_double("surge_mps", c->surge_mps);
  comma();
  j_double("yaw_rate_radps", c->yaw_rate_radps);
  comma();
  j_double("heading_rad", c->heading_rad);
  fputc('}', out);
}

static void planned_path(const usv_msg_PlannedPath *p) {
  fputc('{', out);
  j_u64("vessel_id", p->vessel_id);
  comma();
  j_u64("tick", p->tick);
  comma();
  j_u64("assignment_epoch", p->assignment_epoch);
  comma();
  j_i64("status", p->status);
  comma();
  j_double("length_m", p->length_m);
  comma();
  j_points("waypoints", &p->waypoints);
  fputc('}', out);
}

static void assignment(const usv_msg_Assignment *a) {
  fputc('{', out);
  j_u64("vessel_id", a->vessel_id);
  comma();
  j_u64("tick", a->tick);
  comma();
  j_u64("epoch", a->epoch);
  comma();
  j_i64("phase", a->phase);
  comma();
  j_u64("slot", a->slot);
  comma();
  j_point("point", &a->point);
  comma();
  j_double("point_vx_mps", a->point_vx_mps);
  comma();
  j_double("point_vy_mps", a->point_vy_mps);
  comma();
  j_double("arrival_speed_mps", a->arrival_speed_mps);
  fputc('}', out);
}

static void hunt_status(const usv_msg_HuntStatus *h) {
  fputc('{', out);
  j_u64("tick", h->tick);
  comma();
  j_i64("phase", h->phase);
  comma();
  j_u64("epoch", h->epoch);
  comma();
  j_string("strategy", h->strategy);
  comma();
  j_double("formation_radius_m", h->formation_radius_m);
  comma();
  j_point("formation_centre", &h->formation_centre);
  comma();
  j_u64("assigned_vessels", h->assigned_vessels);
  fputc('}', out);
}

static void write_sample(enum topic_index t, const void *sample) {
  fprintf(out, "{\"topic\":\"%s\",\"sample\":", kTopics[t].name);
  switch (t) {
    case T_VESSEL_STATE: vessel_state(sample); break;
    case T_TARGET_STATE: target_state(sample); break;
    case T_FLEET_STATE: fleet_state(sample); break;
    case T_OBSTACLE_MAP: obstacle_map(sample); break;
    case T_RUN_STATUS: run_status(sample); break;
    case T_VESSEL_COMMAND: vessel_command(sample); break;
    case T_PLANNED_PATH: planned_path(sample); break;
    case T_ASSIGNMENT: assignment(sample); break;
    case T_HUNT_STATUS: hunt_status(sample); break;
    case T_COUNT: break;
  }
  fputs("}\n", out);
}

/* ---- the program ----------------------------------------------------------------------- */

struct config {
  struct usv_cy_options dds;
  const char *out_path;
  double linger_s;
  double max_wall_s;
};

static void usage(FILE *f) {
  fprintf(f,
          "usage: %s --out FILE [--linger-s S] [--max-wall-s S] [--config FILE] [--domain N]\n\n"
          "Subscribes with Cyclone DDS (C API, types from idl/usv.idl by idlc) to every topic of\n"
          "docs/topics.md and writes each sample received to FILE as one JSON line\n"
          "{\"topic\":..., \"sample\":{...}}, doubles with 17 significant digits (exact). Every reader is\n"
          "reliable and keeps all samples; all but usv/vessel_command are transient local.\n\n"
          "  --out FILE       where the JSON lines go ('-': stdout)\n"
          "  --linger-s S     keep reading this long after the world's final run status (default 1)\n"
          "  --max-wall-s S   give up (exit 1) if no final status came within this wall time (default 600)\n"
          "%s"
          "  --help           this text\n\n"
          "reads:   usv/vessel_state, usv/target_state, usv/fleet_state, usv/obstacle_map,\n"
          "         usv/run_status, usv/vessel_command, usv/planned_path, usv/assignment, usv/hunt_status\n"
          "stdout:  \"ready\" once subscribed, then one JSON summary line (samples per topic)\n"
          "exit:    0 the final run status was received; 1 error or --max-wall-s passed; 2 bad flags;\n"
          "         130 stopped by SIGINT/SIGTERM\n",
          kProgram, usv_cy_common_help());
}

static struct config parse_args(int argc, char **argv) {
  struct config c = {.dds = {.program = kProgram, .config = NULL, .domain = -1},
                     .out_path = NULL,
                     .linger_s = 1.0,
                     .max_wall_s = 600.0};
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      exit(0);
    }
    if (usv_cy_take_common_flag(&c.dds, argc, argv, &i)) continue;
    if (i + 1 >= argc) {
      fprintf(stderr, "%s: unknown flag or missing value: %s (see --help)\n", kProgram, a);
      exit(2);
    }
    const char *v = argv[++i];
    if (strcmp(a, "--out") == 0) {
      c.out_path = v;
    } else if (strcmp(a, "--linger-s") == 0) {
      c.linger_s = usv_cy_parse_double(kProgram, "--linger-s", v, 0.0, 3600.0);
    } else if (strcmp(a, "--max-wall-s") == 0) {
      c.max_wall_s = usv_cy_parse_double(kProgram, "--max-wall-s", v, 1.0, 86400.0);
    } else {
      fprintf(stderr, "%s: unknown flag %s (see --help)\n", kProgram, a);
      exit(2);
    }
  }
  if (c.out_path == NULL) {
    fprintf(stderr, "%s: --out FILE is required (see --help)\n", kProgram);
    exit(2);
  }
  return c;
}

struct reader_state {
  dds_entity_t readers[T_COUNT];
  uint64_t samples[T_COUNT];
  uint64_t lost[T_COUNT];
  uint64_t rejected[T_COUNT];
  bool finished;
};

/* Takes and writes everything waiting on reader t; notes a final run status. */
static void drain(struct reader_state *s, enum topic_index t) {
  void *samples[TAKE_BATCH] = {NULL};
  dds_sample_info_t infos[TAKE_BATCH];
  for (;;) {
    const dds_return_t n = dds_take(s->readers[t], samples, infos, TAKE_BATCH, TAKE_BATCH);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      write_sample(t, samples[i]);
      ++s->samples[t];
      if (t == T_RUN_STATUS && ((const usv_msg_RunStatus *)samples[i])->finished) s->finished = true;
    }
    dds_return_loan(s->readers[t], samples, n);
  }
}

static void note_losses(struct reader_state *s) {
  for (int t = 0; t < T_COUNT; ++t) {
    dds_sample_lost_status_t lost;
    dds_sample_rejected_status_t rejected;
    if (dds_get_sample_lost_status(s->readers[t], &lost) == 0) s->lost[t] = lost.total_count;
    if (dds_get_sample_rejected_status(s->readers[t], &rejected) == 0) s->rejected[t] = rejected.total_count;
  }
}

static void print_summary(const struct reader_state *s, const char *ended) {
  printf("{\"summary\":true,\"program\":\"%s\",\"ended\":\"%s\",\"finished\":%s,\"samples\":{", kProgram, ended,
         s->finished ? "true" : "false");
  for (int t = 0; t < T_COUNT; ++t)
    printf("%s\"%s\":%llu", t ? "," : "", kTopics[t].name, (unsigned long long)s->samples[t]);
  printf("},\"lost\":{");
  for (int t = 0; t < T_COUNT; ++t)
    printf("%s\"%s\":%llu", t ? "," : "", kTopics[t].name, (unsigned long long)s->lost[t]);
  printf("},\"rejected\":{");
  for (int t = 0; t < T_COUNT; ++t)
    printf("%s\"%s\":%llu", t ? "," : "", kTopics[t].name, (unsigned long long)s->rejected[t]);
  printf("}}\n");
  fflush(stdout);
}

int main(int argc, char **argv) {
  const struct config c = parse_args(argc, argv);
  if (strcmp(c.out_path, "-") == 0) {
    out = stdout;
  } else if ((out = fopen(c.out_path, "w")) == NULL) {
    fprintf(stderr, "%s: --out %s: cannot open for writing\n", kProgram, c.out_path);
    return 2;
  }
  usv_cy_block_stop_signals();
  const dds_entity_t participant = usv_cy_create_participant(&c.dds);
  const dds_entity_t stop_guard = usv_cy_stop_guard(participant);
  const dds_entity_t waitset = usv_cy_check(kProgram, dds_create_waitset(participant), "waitset");
  usv_cy_check(kProgram, dds_waitset_attach(waitset, stop_guard, T_COUNT), "attach");

  struct reader_state s;
  memset(&s, 0, sizeof s);
  dds_qos_t *state_qos = usv_cy_state_reader_qos(true);
  dds_qos_t *command_qos = usv_cy_command_reader_qos(true);
  for (int t = 0; t < T_COUNT; ++t) {
    const dds_entity_t topic = usv_cy_check(
        kProgram, dds_create_topic(participant, kTopics[t].descriptor, kTopics[t].name, NULL, NULL), kTopics[t].name);
    s.readers[t] = usv_cy_check(
        kProgram, dds_create_reader(participant, topic, kTopics[t].is_command ? command_qos : state_qos, NULL),
        kTopics[t].name);
    const dds_entity_t data = dds_create_readcondition(s.readers[t], DDS_ANY_STATE);
    usv_cy_check(kProgram, dds_waitset_attach(waitset, data, t), "attach");
  }
  dds_delete_qos(state_qos);
  dds_delete_qos(command_qos);
  printf("ready\n");
  fflush(stdout);

  const int64_t give_up_ns = usv_cy_now_ns() + (int64_t)(c.max_wall_s * 1e9);
  int64_t end_ns = give_up_ns;
  const char *ended = "max_wall";
  int status = 1;
  for (;;) {
    if (usv_cy_stop_requested()) {
      ended = "stopped";
      status = 130;
      break;
    }
    const int64_t now = usv_cy_now_ns();
    if (now >= end_ns) {
      if (s.finished) {
        ended = "finished";
        status = 0;
      } else {
        fprintf(stderr, "%s: no final run status within --max-wall-s %g s\n", kProgram, c.max_wall_s);
      }
      break;
    }
    dds_attach_t triggered[T_COUNT + 1];
    const dds_return_t n = dds_waitset_wait(waitset, triggered, T_COUNT + 1, end_ns - now);
    if (n < 0) {
      fprintf(stderr, "%s: dds_waitset_wait failed: %s\n", kProgram, dds_strretcode(n));
      break;
    }
    for (dds_return_t i = 0; i < n; ++i) {
      if (triggered[i] < T_COUNT) drain(&s, (enum topic_index)triggered[i]);
    }
    if (s.finished && end_ns == give_up_ns) end_ns = usv_cy_now_ns() + (int64_t)(c.linger_s * 1e9);
  }
  for (int t = 0; t < T_COUNT; ++t) drain(&s, (enum topic_index)t);
  note_losses(&s);
  fflush(out);
  if (out != stdout) fclose(out);
  print_summary(&s, ended);
  /* No orderly participant leave: it can abort a Fast DDS 2.9.1 peer (docs/topics.md). */
  fflush(NULL);
  _Exit(status);
}
