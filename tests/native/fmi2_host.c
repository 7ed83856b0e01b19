/* fmi2_host: a small FMI 2.0 co-simulation master in plain C (POSIX, dlopen).
 *
 * Usage: fmi2_host SPEC_FILE
 *
 * SPEC_FILE is line based; blank lines and lines starting with '#' are ignored; fields are
 * separated by blanks (so names, paths and GUIDs hold no blank). An FMU is declared before
 * any line that names it.
 *
 *   fmu NAME UNZIPPED_DIR MODEL_IDENTIFIER GUID
 *       loads UNZIPPED_DIR/binaries/linux64/MODEL_IDENTIFIER.so, instance name NAME
 *   set NAME TYPE VR VALUE
 *       TYPE r (Real), i (Integer), b (Boolean: 0/1/true/false) or s (String: the rest of the
 *       line after the one blank following VR, with \n, \t and \\ unescaped); applied after
 *       fmi2Instantiate and fmi2SetupExperiment, before fmi2EnterInitializationMode
 *   connect SRCNAME TYPE SRCVR DSTNAME DSTVR
 *       before each fmi2DoStep of DSTNAME, SRCVR of SRCNAME is got and set as DSTVR of DSTNAME;
 *       the FMUs step in the order they are declared, so a source declared before its
 *       destination gives its value of the same step (after its fmi2DoStep), a later one its
 *       value of the previous communication point
 *   output NAME TYPE VR LABEL
 *       a column of the output
 *   run START STOP STEP
 *       communication points START + k STEP (the last step shortened to end at STOP), the
 *       way FMPy's simulate_fmu places them
 *
 * Output: CSV on stdout, header "time,LABEL1,..." then one row at START after initialisation
 * and one after each communication step; Reals printed with %.17g, Booleans as 0/1, Strings
 * in double quotes. FMU log messages go to stderr as "[NAME] STATUS CATEGORY: MESSAGE".
 *
 * Exit status: 0 success; 1 usage or spec error; 2 an FMI call returned fmi2Discard;
 * 3 fmi2Error, fmi2Fatal or fmi2Pending (or fmi2Instantiate returned NULL); 4 dlopen or dlsym
 * failed. On a failed call the host names the call, the FMU, the time and the status on
 * stderr, then still terminates (where the FMU's state allows it), frees every instance and
 * closes every library.
 *
 * The FMI 2.0 headers are not part of this file: compile with -I pointing at the folder
 * holding fmi2Functions.h (e.g. FMPy's fmpy/c-code): cc -Wall -o fmi2_host fmi2_host.c -ldl
 */
#define _XOPEN_SOURCE 700  /* getline, realpath */
#include <ctype.h>
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fmi2Functions.h"

enum { EXIT_SPEC = 1, EXIT_DISCARD = 2, EXIT_ERROR = 3, EXIT_LOAD = 4 };

typedef struct {
    char *name, *dir, *model_identifier, *guid;
    void *lib;
    fmi2Component c;
    fmi2CallbackFunctions callbacks;
    int initialising;  /* fmi2EnterInitializationMode returned: fmi2Terminate is allowed */
    int broken;        /* returned fmi2Error: only fmi2FreeInstance is allowed */
    int fatal;         /* returned fmi2Fatal: no call at all is allowed */
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_initialization_mode;
    fmi2ExitInitializationModeTYPE *exit_initialization_mode;
    fmi2TerminateTYPE *terminate;
    fmi2DoStepTYPE *do_step;
    fmi2GetRealTYPE *get_real;
    fmi2GetIntegerTYPE *get_integer;
    fmi2GetBooleanTYPE *get_boolean;
    fmi2GetStringTYPE *get_string;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2SetBooleanTYPE *set_boolean;
    fmi2SetStringTYPE *set_string;
} Fmu;

typedef struct { int fmu; char type; fmi2ValueReference vr; char *value; } Set;
typedef struct { int src; char type; fmi2ValueReference src_vr; int dst; fmi2ValueReference dst_vr; } Connection;
typedef struct { int fmu; char type; fmi2ValueReference vr; char *label; } Output;

static Fmu *fmus;
static Set *sets;
static Connection *connections;
static Output *outputs;
static size_t n_fmus, n_sets, n_connections, n_outputs;
static double t_start, t_stop, t_step;
static double t_now;  /* the current communication point, for messages */
static int have_run;
static int exit_code;

static const char *status_name(fmi2Status s) {
    switch (s) {
    case fmi2OK: return "fmi2OK";
    case fmi2Warning: return "fmi2Warning";
    case fmi2Discard: return "fmi2Discard";
    case fmi2Error: return "fmi2Error";
    case fmi2Fatal: return "fmi2Fatal";
    case fmi2Pending: return "fmi2Pending";
    }
    return "unknown status";
}

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list ap;
    va_start(ap, message);
    int n = vsnprintf(NULL, 0, message ? message : "", ap);
    va_end(ap);
    char small[1024], *text = small;
    if (n >= (int)sizeof small && !(text = malloc((size_t)n + 1))) {
        text = small;
        n = (int)sizeof small - 1;
    }
    va_start(ap, message);
    vsnprintf(text, (size_t)(n < 0 ? 1 : n + 1), message ? message : "", ap);
    va_end(ap);
    fprintf(stderr, "[%s] %s %s: %s\n", instance ? instance : "?", status_name(status),
            category ? category : "", n < 0 ? "(unprintable message)" : text);
    if (text != small) free(text);
}

/* Record a failed status of call on fmu at time t. Returns nonzero when the run must stop. */
static int failed(Fmu *f, const char *call, double t, fmi2Status s) {
    if (s == fmi2OK || s == fmi2Warning) return 0;
    fprintf(stderr, "fmi2_host: %s of FMU '%s' at t=%.17g returned %s\n", call, f->name, t,
            status_name(s));
    int code = s == fmi2Discard ? EXIT_DISCARD : EXIT_ERROR;
    if (code > exit_code) exit_code = code;
    if (s == fmi2Error || s == fmi2Pending) f->broken = 1;
    if (s == fmi2Fatal) f->fatal = 1;
    return 1;
}

static void *xmalloc(size_t n) {
    void *p = calloc(1, n ? n : 1);
    if (!p) { perror("fmi2_host"); exit(EXIT_ERROR); }
    return p;
}

static char *xstrdup(const char *s) {
    char *p = xmalloc(strlen(s) + 1);
    return strcpy(p, s);
}

/* array (count elements of size bytes) grown by one zeroed element. */
static void *grown(void *array, size_t count, size_t size) {
    char *p = realloc(array, (count + 1) * size);
    if (!p) { perror("fmi2_host"); exit(EXIT_ERROR); }
    memset(p + count * size, 0, size);
    return p;
}

/* Appends a zeroed element to array (count elements); evaluates to its address. */
#define GROW(array, count) ((array) = grown((array), (count), sizeof *(array)), &(array)[(count)++])

static int spec_error(const char *file, int line, const char *what) {
    fprintf(stderr, "fmi2_host: %s:%d: %s\n", file, line, what);
    return EXIT_SPEC;
}

static int find_fmu(const char *name) {
    for (size_t i = 0; i < n_fmus; i++)
        if (strcmp(fmus[i].name, name) == 0) return (int)i;
    return -1;
}

static int parse_vr(const char *s, fmi2ValueReference *vr) {
    char *end;
    errno = 0;
    unsigned long v = strtoul(s, &end, 10);
    if (errno || *end || end == s || v > UINT_MAX || s[0] == '-') return 0;
    *vr = (fmi2ValueReference)v;
    return 1;
}

static int parse_double(const char *s, double *x) {
    char *end;
    errno = 0;
    *x = strtod(s, &end);
    return !errno && !*end && end != s;
}

static int parse_int(const char *s, long *x) {
    char *end;
    errno = 0;
    *x = strtol(s, &end, 10);
    return !errno && !*end && end != s && *x >= INT_MIN && *x <= INT_MAX;
}

static int valid_type(const char *t) { return t[0] && !t[1] && strchr("ribs", t[0]); }

/* Splits up to max blank-separated fields of line; rest (if given) gets what follows the
   field number max and the one blank after it. Returns the number of fields. */
static int split(char *line, char **field, int max, char **rest) {
    int n = 0;
    char *p = line;
    if (rest) *rest = NULL;
    while (n < max) {
        while (*p == ' ' || *p == '\t') p++;
        if (!*p) break;
        field[n++] = p;
        while (*p && *p != ' ' && *p != '\t') p++;
        if (!*p) break;
        *p++ = '\0';
        if (n == max && rest) { *rest = p; return n; }
    }
    if (rest && n == max && !*rest) *rest = p;
    return n;
}

static void unescape(char *s) {
    char *o = s;
    for (; *s; s++) {
        if (*s == '\\' && s[1]) {
            s++;
            *o++ = *s == 'n' ? '\n' : *s == 't' ? '\t' : *s;
        } else {
            *o++ = *s;
        }
    }
    *o = '\0';
}

static int parse_spec(const char *file) {
    FILE *in = fopen(file, "r");
    if (!in) {
        fprintf(stderr, "fmi2_host: cannot open %s: %s\n", file, strerror(errno));
        return EXIT_SPEC;
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    int lineno = 0, rc = 0;
    while (!rc && (len = getline(&line, &cap, in)) >= 0) {
        lineno++;
        while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
        char *f[8], *rest;
        char *p = line;
        while (*p == ' ' || *p == '\t') p++;
        if (!*p || *p == '#') continue;
        if (strncmp(p, "set", 3) == 0 && (p[3] == ' ' || p[3] == '\t')) {
            int n = split(p, f, 4, &rest);
            Set *s;
            if (n != 4 || !rest) { rc = spec_error(file, lineno, "set NAME TYPE VR VALUE"); break; }
            int i = find_fmu(f[1]);
            if (i < 0) { rc = spec_error(file, lineno, "set: unknown FMU name"); break; }
            if (!valid_type(f[2])) { rc = spec_error(file, lineno, "set: TYPE is one of r i b s"); break; }
            s = GROW(sets, n_sets);
            s->fmu = i;
            s->type = f[2][0];
            if (!parse_vr(f[3], &s->vr)) { rc = spec_error(file, lineno, "set: bad value reference"); break; }
            s->value = xstrdup(rest);
            if (s->type == 's') {
                unescape(s->value);
            } else {
                /* a number or a Boolean: one field */
                char *v = s->value, *e;
                while (*v == ' ' || *v == '\t') v++;
                for (e = v + strlen(v); e > v && isspace((unsigned char)e[-1]); e--) {}
                *e = '\0';
                memmove(s->value, v, strlen(v) + 1);
                double x;
                long k;
                int ok = s->type == 'r' ? parse_double(s->value, &x)
                       : s->type == 'i' ? parse_int(s->value, &k)
                       : (!strcmp(s->value, "0") || !strcmp(s->value, "1") ||
                          !strcmp(s->value, "true") || !strcmp(s->value, "false"));
                if (!ok) { rc = spec_error(file, lineno, "set: bad value for its type"); break; }
            }
            continue;
        }
        int n = split(p, f, 8, NULL);
        if (!strcmp(f[0], "fmu")) {
            if (n != 5) { rc = spec_error(file, lineno, "fmu NAME UNZIPPED_DIR MODEL_IDENTIFIER GUID"); break; }
            if (find_fmu(f[1]) >= 0) { rc = spec_error(file, lineno, "fmu: name declared twice"); break; }
            Fmu *m = GROW(fmus, n_fmus);
            m->name = xstrdup(f[1]);
            m->dir = xstrdup(f[2]);
            m->model_identifier = xstrdup(f[3]);
            m->guid = xstrdup(f[4]);
        } else if (!strcmp(f[0], "connect")) {
            if (n != 6) { rc = spec_error(file, lineno, "connect SRCNAME TYPE SRCVR DSTNAME DSTVR"); break; }
            Connection *c = GROW(connections, n_connections);
            c->src = find_fmu(f[1]);
            c->dst = find_fmu(f[4]);
            c->type = f[2][0];
            if (c->src < 0 || c->dst < 0) { rc = spec_error(file, lineno, "connect: unknown FMU name"); break; }
            if (!valid_type(f[2])) { rc = spec_error(file, lineno, "connect: TYPE is one of r i b s"); break; }
            if (!parse_vr(f[3], &c->src_vr) || !parse_vr(f[5], &c->dst_vr)) {
                rc = spec_error(file, lineno, "connect: bad value reference");
                break;
            }
        } else if (!strcmp(f[0], "output")) {
            if (n != 5) { rc = spec_error(file, lineno, "output NAME TYPE VR LABEL"); break; }
            Output *o = GROW(outputs, n_outputs);
            o->fmu = find_fmu(f[1]);
            o->type = f[2][0];
            o->label = xstrdup(f[4]);
            if (o->fmu < 0) { rc = spec_error(file, lineno, "output: unknown FMU name"); break; }
            if (!valid_type(f[2])) { rc = spec_error(file, lineno, "output: TYPE is one of r i b s"); break; }
            if (!parse_vr(f[3], &o->vr)) { rc = spec_error(file, lineno, "output: bad value reference"); break; }
        } else if (!strcmp(f[0], "run")) {
            if (n != 4 || !parse_double(f[1], &t_start) || !parse_double(f[2], &t_stop) ||
                !parse_double(f[3], &t_step) || !(t_step > 0) || !(t_stop >= t_start)) {
                rc = spec_error(file, lineno, "run START STOP STEP (STEP > 0, STOP >= START)");
                break;
            }
            have_run = 1;
        } else {
            rc = spec_error(file, lineno, "unknown keyword (fmu, set, connect, output, run)");
        }
    }
    free(line);
    fclose(in);
    if (!rc && !n_fmus) rc = spec_error(file, lineno, "no fmu line");
    if (!rc && !have_run) rc = spec_error(file, lineno, "no run line");
    return rc;
}

/* POSIX guarantees that a function pointer fits a void *: copy dlsym's bytes into the field
   (neither an ISO-C cast of object to function pointer nor a type-punned store). */
#define RESOLVE(f, field, symbol)                                                        \
    do {                                                                                 \
        dlerror();                                                                       \
        void *sym_ = dlsym((f)->lib, symbol);                                            \
        if (!sym_) {                                                                     \
            const char *e = dlerror();                                                   \
            fprintf(stderr, "fmi2_host: FMU '%s': missing symbol %s: %s\n", (f)->name,   \
                    symbol, e ? e : "(null)");                                           \
            return EXIT_LOAD;                                                            \
        }                                                                                \
        memcpy(&(f)->field, &sym_, sizeof (f)->field);                                   \
    } while (0)

typedef char function_pointers_fit_void_pointers[sizeof(fmi2DoStepTYPE *) == sizeof(void *) ? 1 : -1];

static int load(Fmu *f) {
    size_t n = strlen(f->dir) + strlen(f->model_identifier) + 32;
    char *path = xmalloc(n);
    snprintf(path, n, "%s/binaries/linux64/%s.so", f->dir, f->model_identifier);
    f->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->lib) {
        const char *e = dlerror();
        fprintf(stderr, "fmi2_host: FMU '%s': cannot load %s: %s\n", f->name, path, e ? e : "(null)");
        free(path);
        return EXIT_LOAD;
    }
    free(path);
    RESOLVE(f, instantiate, "fmi2Instantiate");
    RESOLVE(f, free_instance, "fmi2FreeInstance");
    RESOLVE(f, setup_experiment, "fmi2SetupExperiment");
    RESOLVE(f, enter_initialization_mode, "fmi2EnterInitializationMode");
    RESOLVE(f, exit_initialization_mode, "fmi2ExitInitializationMode");
    RESOLVE(f, terminate, "fmi2Terminate");
    RESOLVE(f, do_step, "fmi2DoStep");
    RESOLVE(f, get_real, "fmi2GetReal");
    RESOLVE(f, get_integer, "fmi2GetInteger");
    RESOLVE(f, get_boolean, "fmi2GetBoolean");
    RESOLVE(f, get_string, "fmi2GetString");
    RESOLVE(f, set_real, "fmi2SetReal");
    RESOLVE(f, set_integer, "fmi2SetInteger");
    RESOLVE(f, set_boolean, "fmi2SetBoolean");
    RESOLVE(f, set_string, "fmi2SetString");
    return 0;
}

/* file:// URI of DIR/resources, DIR made absolute, reserved characters percent-encoded. */
static char *resource_uri(const char *dir) {
    char *abs = realpath(dir, NULL);
    if (!abs) abs = xstrdup(dir);
    const char *tail = "/resources";
    size_t n = strlen(abs) + strlen(tail);
    char *uri = xmalloc(3 * n + 8), *o = uri;
    o += sprintf(o, "file://");
    for (int part = 0; part < 2; part++) {
        for (const unsigned char *p = (const unsigned char *)(part ? tail : abs); *p; p++) {
            if (isalnum(*p) || strchr("/-._~", *p)) *o++ = (char)*p;
            else o += sprintf(o, "%%%02X", *p);
        }
    }
    *o = '\0';
    free(abs);
    return uri;
}

/* Copies one value: get from src, set on dst. Returns nonzero on failure. */
static int transfer(const Connection *c, double t) {
    Fmu *s = &fmus[c->src], *d = &fmus[c->dst];
    fmi2Status st;
    switch (c->type) {
    case 'r': {
        fmi2Real v;
        if (failed(s, "fmi2GetReal", t, s->get_real(s->c, &c->src_vr, 1, &v))) return 1;
        return failed(d, "fmi2SetReal", t, d->set_real(d->c, &c->dst_vr, 1, &v));
    }
    case 'i': {
        fmi2Integer v;
        if (failed(s, "fmi2GetInteger", t, s->get_integer(s->c, &c->src_vr, 1, &v))) return 1;
        return failed(d, "fmi2SetInteger", t, d->set_integer(d->c, &c->dst_vr, 1, &v));
    }
    case 'b': {
        fmi2Boolean v;
        if (failed(s, "fmi2GetBoolean", t, s->get_boolean(s->c, &c->src_vr, 1, &v))) return 1;
        return failed(d, "fmi2SetBoolean", t, d->set_boolean(d->c, &c->dst_vr, 1, &v));
    }
    default: {
        fmi2String v = NULL;
        if (failed(s, "fmi2GetString", t, s->get_string(s->c, &c->src_vr, 1, &v))) return 1;
        /* v belongs to src until its next call: copy it before handing it on */
        char *copy = xstrdup(v ? v : "");
        fmi2String cv = copy;
        st = d->set_string(d->c, &c->dst_vr, 1, &cv);
        free(copy);
        return failed(d, "fmi2SetString", t, st);
    }
    }
}

static int apply_set(const Set *s) {
    Fmu *f = &fmus[s->fmu];
    switch (s->type) {
    case 'r': {
        fmi2Real v = strtod(s->value, NULL);
        return failed(f, "fmi2SetReal", t_start, f->set_real(f->c, &s->vr, 1, &v));
    }
    case 'i': {
        fmi2Integer v = (fmi2Integer)strtol(s->value, NULL, 10);
        return failed(f, "fmi2SetInteger", t_start, f->set_integer(f->c, &s->vr, 1, &v));
    }
    case 'b': {
        fmi2Boolean v = (!strcmp(s->value, "1") || !strcmp(s->value, "true")) ? fmi2True : fmi2False;
        return failed(f, "fmi2SetBoolean", t_start, f->set_boolean(f->c, &s->vr, 1, &v));
    }
    default: {
        fmi2String v = s->value;
        return failed(f, "fmi2SetString", t_start, f->set_string(f->c, &s->vr, 1, &v));
    }
    }
}

static void print_csv_string(const char *s) {
    putchar('"');
    for (; s && *s; s++) {
        if (*s == '"') putchar('"');
        putchar(*s);
    }
    putchar('"');
}

/* Prints the row of communication point t. Returns nonzero on failure. */
static int print_row(double t) {
    printf("%.17g", t);
    for (size_t i = 0; i < n_outputs; i++) {
        const Output *o = &outputs[i];
        Fmu *f = &fmus[o->fmu];
        putchar(',');
        switch (o->type) {
        case 'r': {
            fmi2Real v = 0;
            if (failed(f, "fmi2GetReal", t, f->get_real(f->c, &o->vr, 1, &v))) return 1;
            printf("%.17g", v);
            break;
        }
        case 'i': {
            fmi2Integer v = 0;
            if (failed(f, "fmi2GetInteger", t, f->get_integer(f->c, &o->vr, 1, &v))) return 1;
            printf("%d", (int)v);
            break;
        }
        case 'b': {
            fmi2Boolean v = 0;
            if (failed(f, "fmi2GetBoolean", t, f->get_boolean(f->c, &o->vr, 1, &v))) return 1;
            printf("%d", v ? 1 : 0);
            break;
        }
        default: {
            fmi2String v = NULL;
            if (failed(f, "fmi2GetString", t, f->get_string(f->c, &o->vr, 1, &v))) return 1;
            print_csv_string(v);
        }
        }
    }
    putchar('\n');
    return 0;
}

static int close_to(double a, double b) {  /* math.isclose(a, b) of Python: rel_tol 1e-9 */
    return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b));
}

static int simulate(void) {
    t_now = t_start;
    for (size_t i = 0; i < n_fmus; i++) {
        Fmu *f = &fmus[i];
        char *uri = resource_uri(f->dir);
        f->callbacks.logger = logger;
        f->callbacks.allocateMemory = calloc;
        f->callbacks.freeMemory = free;
        f->callbacks.stepFinished = NULL;
        f->callbacks.componentEnvironment = f;
        f->c = f->instantiate(f->name, fmi2CoSimulation, f->guid, uri, &f->callbacks,
                              fmi2False, fmi2True);
        free(uri);
        if (!f->c) {
            fprintf(stderr, "fmi2_host: fmi2Instantiate of FMU '%s' at t=%.17g returned NULL\n",
                    f->name, t_start);
            exit_code = EXIT_ERROR;
            return 1;
        }
        if (failed(f, "fmi2SetupExperiment", t_start,
                   f->setup_experiment(f->c, fmi2False, 0.0, t_start, fmi2True, t_stop)))
            return 1;
    }
    for (size_t i = 0; i < n_sets; i++)
        if (apply_set(&sets[i])) return 1;
    for (size_t i = 0; i < n_fmus; i++) {
        Fmu *f = &fmus[i];
        fmi2Status st = f->enter_initialization_mode(f->c);
        f->initialising = 1;
        if (failed(f, "fmi2EnterInitializationMode", t_start, st)) return 1;
    }
    for (size_t i = 0; i < n_fmus; i++) {
        Fmu *f = &fmus[i];
        if (failed(f, "fmi2ExitInitializationMode", t_start, f->exit_initialization_mode(f->c)))
            return 1;
    }

    printf("time");
    for (size_t i = 0; i < n_outputs; i++) printf(",%s", outputs[i].label);
    putchar('\n');
    if (print_row(t_start)) return 1;

    double t = t_start;
    for (long k = 1; !(t > t_stop || close_to(t, t_stop)); k++) {
        double next = t_start + (double)k * t_step;
        if (next > t_stop && !close_to(next, t_stop)) next = t_stop;
        double h = next - t;
        for (size_t i = 0; i < n_fmus; i++) {
            Fmu *f = &fmus[i];
            for (size_t j = 0; j < n_connections; j++)
                if (connections[j].dst == (int)i && transfer(&connections[j], t)) return 1;
            if (failed(f, "fmi2DoStep", t, f->do_step(f->c, t, h, fmi2True))) return 1;
        }
        t = t_now = next;
        if (print_row(t)) return 1;
    }
    return 0;
}

/* Terminates (where allowed) and frees every instance, then closes every library. */
static void shut_down(double t) {
    for (size_t i = 0; i < n_fmus; i++) {
        Fmu *f = &fmus[i];
        if (!f->c || f->fatal) continue;
        if (f->initialising && !f->broken)
            failed(f, "fmi2Terminate", t, f->terminate(f->c));
        f->free_instance(f->c);
        f->c = NULL;
    }
    for (size_t i = 0; i < n_fmus; i++) {
        if (fmus[i].lib && dlclose(fmus[i].lib)) {
            fprintf(stderr, "fmi2_host: FMU '%s': dlclose: %s\n", fmus[i].name, dlerror());
        }
        fmus[i].lib = NULL;
    }
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s SPEC_FILE\n", argv[0]);
        return EXIT_SPEC;
    }
    int rc = parse_spec(argv[1]);
    if (rc) return rc;
    for (size_t i = 0; i < n_fmus && !rc; i++) rc = load(&fmus[i]);
    if (rc) {
        for (size_t i = 0; i < n_fmus; i++)
            if (fmus[i].lib) dlclose(fmus[i].lib);
        return rc;
    }
    simulate();
    fflush(stdout);
    shut_down(t_now);
    fflush(stdout);
    fflush(stderr);
    /* Every instance is freed and every library closed. Leave without the process's exit
       handlers: libraries an FMU pulled in (an embedded CPython's extension modules, their
       Fortran runtimes) may crash in theirs, after all FMI calls have returned. */
    _exit(exit_code);
}
