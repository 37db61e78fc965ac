/* QEMU TCG plugin: counts guest instructions executed between two marker addresses.
 *
 *   qemu-system-arm ... -plugin libdct_insn_window.so,begin=0xADDR,end=0xADDR,out=FILE
 *                      [,profile=PFILE]
 *
 * Every executed instruction adds one to a counter (an inline add, exact, per instruction).
 * When the instruction at `begin` executes, the counter is remembered; when the one at `end`
 * executes, the difference is one window. FILE gets one line per window, in order. The guest
 * calls dct_mark_begin() and dct_mark_end() around the code to measure; the markers' own few
 * instructions are in every window (tests/mcu subtracts an empty window measured first).
 * With profile=PFILE, every instruction executed inside a window is also counted by address,
 * and PFILE gets "0xADDR COUNT" lines at exit (tests/mcu/tools/profile.py maps them to
 * functions); profile_mod=N,profile_rem=R restricts it to windows whose index % N == R
 * (window 0 is the empty one, so mod=10,rem=1 is the replay's 10 ms runs). Single vCPU machines
 * only (the Cortex-M boards). Exit status of QEMU is untouched. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qemu_plugin_api_v1.h"

QEMU_PLUGIN_EXPORT int qemu_plugin_version = DCT_QEMU_PLUGIN_API_VERSION;

static uint64_t g_executed; /* instructions executed so far */
static uint64_t g_window_start;
static int g_in_window;
static uint64_t g_begin_addr, g_end_addr;
static uint64_t g_windows, g_unbalanced;
static FILE* g_out;
static uint64_t g_profile_mod = 1, g_profile_rem; /* profile windows with index % mod == rem */
static int g_profile_this_window = 1;

/* Profile: counts per halfword address below PROFILE_LIMIT_BYTES (code memory of the boards). */
#define PROFILE_LIMIT_BYTES (1u << 20)
static uint64_t* g_profile;
static const char* g_profile_path;

static void on_insn_profile(unsigned int vcpu, void* userdata) {
  (void)vcpu;
  if (g_in_window && g_profile_this_window) ++g_profile[(uintptr_t)userdata];
}

static void on_begin(unsigned int vcpu, void* userdata) {
  (void)vcpu;
  (void)userdata;
  if (g_in_window) ++g_unbalanced;
  g_in_window = 1;
  g_profile_this_window = (g_windows % g_profile_mod) == g_profile_rem;
  g_window_start = g_executed;
}

static void on_end(unsigned int vcpu, void* userdata) {
  (void)vcpu;
  (void)userdata;
  if (!g_in_window) {
    ++g_unbalanced;
    return;
  }
  g_in_window = 0;
  ++g_windows;
  fprintf(g_out, "%" PRIu64 "\n", g_executed - g_window_start);
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &g_executed, 1);
    const uint64_t addr = qemu_plugin_insn_vaddr(insn);
    if (g_profile != NULL && addr < PROFILE_LIMIT_BYTES) {
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_insn_profile, QEMU_PLUGIN_CB_NO_REGS,
                                             (void*)(uintptr_t)(addr / 2));
    }
    if (addr == g_begin_addr) {
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
    } else if (addr == g_end_addr) {
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
    }
  }
}

static void on_exit_cb(qemu_plugin_id_t id, void* userdata) {
  (void)id;
  (void)userdata;
  char line[160];
  snprintf(line, sizeof line,
           "insn_window: %" PRIu64 " windows, %" PRIu64 " unbalanced markers, %" PRIu64
           " instructions in total\n",
           g_windows, g_unbalanced, g_executed);
  qemu_plugin_outs(line);
  if (g_out != NULL) fclose(g_out);
  g_out = NULL;
  if (g_profile != NULL) {
    FILE* p = fopen(g_profile_path, "w");
    if (p != NULL) {
      for (uint64_t i = 0; i < PROFILE_LIMIT_BYTES / 2; ++i) {
        if (g_profile[i] != 0) fprintf(p, "0x%" PRIx64 " %" PRIu64 "\n", i * 2, g_profile[i]);
      }
      fclose(p);
    }
    free(g_profile);
    g_profile = NULL;
  }
}

/* Thumb function symbols carry bit 0 set; instruction addresses do not. */
static int parse_addr(const char* text, uint64_t* out) {
  char* end = NULL;
  const unsigned long long v = strtoull(text, &end, 0);
  if (end == text || *end != '\0') return 0;
  *out = (uint64_t)v & ~(uint64_t)1;
  return 1;
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc,
                                           char** argv) {
  const char* out_path = NULL;
  int have_begin = 0, have_end = 0;
  if (info->system_emulation && info->system.max_vcpus > 1) {
    fprintf(stderr, "insn_window: single-vCPU machines only\n");
    return -1;
  }
  for (int i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "begin=", 6) == 0) {
      have_begin = parse_addr(argv[i] + 6, &g_begin_addr);
    } else if (strncmp(argv[i], "end=", 4) == 0) {
      have_end = parse_addr(argv[i] + 4, &g_end_addr);
    } else if (strncmp(argv[i], "out=", 4) == 0) {
      out_path = argv[i] + 4;
    } else if (strncmp(argv[i], "profile=", 8) == 0) {
      g_profile_path = argv[i] + 8;
    } else if (strncmp(argv[i], "profile_mod=", 12) == 0) {
      g_profile_mod = strtoull(argv[i] + 12, NULL, 0);
      if (g_profile_mod == 0) g_profile_mod = 1;
    } else if (strncmp(argv[i], "profile_rem=", 12) == 0) {
      g_profile_rem = strtoull(argv[i] + 12, NULL, 0);
    } else {
      fprintf(stderr,
              "insn_window: unknown argument '%s' (begin=ADDR,end=ADDR,out=FILE[,profile=FILE])\n",
              argv[i]);
      return -1;
    }
  }
  if (!have_begin || !have_end || out_path == NULL || g_begin_addr == g_end_addr) {
    fprintf(stderr, "insn_window: need begin=ADDR,end=ADDR (distinct) and out=FILE\n");
    return -1;
  }
  g_out = fopen(out_path, "w");
  if (g_out == NULL) {
    fprintf(stderr, "insn_window: cannot write '%s'\n", out_path);
    return -1;
  }
  if (g_profile_path != NULL) {
    g_profile = calloc(PROFILE_LIMIT_BYTES / 2, sizeof *g_profile);
    if (g_profile == NULL) {
      fprintf(stderr, "insn_window: no memory for the profile\n");
      return -1;
    }
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  qemu_plugin_register_atexit_cb(id, on_exit_cb, NULL);
  return 0;
}
