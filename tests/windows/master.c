/* A minimal FMI 2.0 Co-Simulation master, one source for Linux (dlopen) and Windows (LoadLibrary),
 * so that tests/windows.rs can run the same script through an FMU's .so and its .dll (under wine)
 * and compare the outputs bit for bit.
 *
 * usage: master LIBRARY SCRIPT
 *
 * The script has one command per line; every Real is the hexadecimal bit pattern of an IEEE double,
 * so that no C library's decimal conversion can differ between the two builds:
 *   instantiate GUID          fmi2Instantiate(CoSimulation), fmi2SetupExperiment(t0 = 0)
 *   real VR BITS              fmi2SetReal of one variable
 *   integer VR VALUE          fmi2SetInteger of one variable
 *   initialize                fmi2EnterInitializationMode, fmi2ExitInitializationMode
 *   inputs N VR...            the value references that each `step` sets, in order
 *   outputs N VR...           the value references printed after each `step`, in order
 *   step T H BITS...          set the inputs, fmi2DoStep(T, H), print the outputs in hex
 *   save FILE                 fmi2GetFMUstate, fmi2SerializeFMUstate into FILE
 *   restore FILE              fmi2DeSerializeFMUstate from FILE, fmi2SetFMUstate
 * Anything but fmi2OK or fmi2Warning (the linear tyre's negative-load warning on the double bump,
 * logged on stderr like every message) ends the run with exit status 1 and a message on stderr. */
#include <stdarg.h>

#include "../common/master.h"

/* The FMI 2.0 C types this master needs (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef int fmi2Status; /* fmi2OK = 0, fmi2Warning = 1 */
typedef void (*fmi2CallbackLogger)(void *, const char *, fmi2Status, const char *, const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void logger(void *environment, const char *instance, fmi2Status status, const char *category,
                   const char *message, ...) {
    (void)environment;
    va_list arguments;
    va_start(arguments, message);
    fprintf(stderr, "[%s] %s (status %d): ", category, instance, status);
    vfprintf(stderr, message, arguments);
    fprintf(stderr, "\n");
    va_end(arguments);
}

int main(int argc, char **argv) {
    FILE *script = open_master(argc, argv);

    typedef fmi2Component (*Instantiate)(const char *, int, const char *, const char *,
                                         const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    typedef fmi2Status (*Setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
    typedef fmi2Status (*Plain)(fmi2Component);
    typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
    typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
    typedef fmi2Status (*SetInteger)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Integer *);
    typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    typedef fmi2Status (*GetState)(fmi2Component, fmi2FMUstate *);
    typedef fmi2Status (*SetState)(fmi2Component, fmi2FMUstate);
    typedef fmi2Status (*StateSize)(fmi2Component, fmi2FMUstate, size_t *);
    typedef fmi2Status (*Serialize)(fmi2Component, fmi2FMUstate, char *, size_t);
    typedef fmi2Status (*Deserialize)(fmi2Component, const char *, size_t, fmi2FMUstate *);

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = NULL;
    fmi2ValueReference inputs[MAX_VARIABLES], outputs[MAX_VARIABLES];
    size_t n_inputs = 0, n_outputs = 0;
    char line[MAX_LINE];
    while (fgets(line, sizeof line, script)) {
        char *command = strtok(line, " \n");
        char *rest = strtok(NULL, "\n");
        if (!command) continue;
        if (!strcmp(command, "instantiate")) {
            c = ((Instantiate)function("fmi2Instantiate"))("master", 1, rest, "", &callbacks, 0, 0);
            if (!c) fail("fmi2Instantiate returned NULL");
            check(((Setup)function("fmi2SetupExperiment"))(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
        } else if (!strcmp(command, "real")) {
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(strtok(rest, " "), NULL, 10);
            fmi2Real value = real_of(strtok(NULL, " \n"));
            check(((SetReal)function("fmi2SetReal"))(c, &vr, 1, &value), "fmi2SetReal");
        } else if (!strcmp(command, "integer")) {
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(strtok(rest, " "), NULL, 10);
            fmi2Integer value = (fmi2Integer)strtol(strtok(NULL, " \n"), NULL, 10);
            check(((SetInteger)function("fmi2SetInteger"))(c, &vr, 1, &value), "fmi2SetInteger");
        } else if (!strcmp(command, "initialize")) {
            check(((Plain)function("fmi2EnterInitializationMode"))(c), "fmi2EnterInitializationMode");
            check(((Plain)function("fmi2ExitInitializationMode"))(c), "fmi2ExitInitializationMode");
        } else if (!strcmp(command, "inputs")) {
            n_inputs = read_references(rest, inputs);
        } else if (!strcmp(command, "outputs")) {
            n_outputs = read_references(rest, outputs);
        } else if (!strcmp(command, "step")) {
            fmi2Real t = real_of(strtok(rest, " ")), h = real_of(strtok(NULL, " \n"));
            fmi2Real values[MAX_VARIABLES];
            read_inputs(n_inputs, values);
            if (n_inputs) check(((SetReal)function("fmi2SetReal"))(c, inputs, n_inputs, values), "fmi2SetReal");
            check(((DoStep)function("fmi2DoStep"))(c, t, h, 1), "fmi2DoStep");
            check(((GetReal)function("fmi2GetReal"))(c, outputs, n_outputs, values), "fmi2GetReal");
            for (size_t i = 0; i < n_outputs; i++) print_bits(values[i], i == 0);
            printf("\n");
        } else if (!strcmp(command, "save")) {
            fmi2FMUstate state = NULL;
            size_t size = 0;
            check(((GetState)function("fmi2GetFMUstate"))(c, &state), "fmi2GetFMUstate");
            check(((StateSize)function("fmi2SerializedFMUstateSize"))(c, state, &size), "fmi2SerializedFMUstateSize");
            char *bytes = malloc(size);
            if (!bytes) fail("out of memory");
            check(((Serialize)function("fmi2SerializeFMUstate"))(c, state, bytes, size), "fmi2SerializeFMUstate");
            write_state(rest, bytes, size);
            free(bytes);
        } else if (!strcmp(command, "restore")) {
            size_t size = 0;
            char *bytes = read_state(rest, &size);
            fmi2FMUstate state = NULL;
            check(((Deserialize)function("fmi2DeSerializeFMUstate"))(c, bytes, size, &state), "fmi2DeSerializeFMUstate");
            check(((SetState)function("fmi2SetFMUstate"))(c, state), "fmi2SetFMUstate");
            free(bytes);
        } else {
            fail("unknown command in the script");
        }
    }
    fclose(script);
    if (c) {
        check(((Plain)function("fmi2Terminate"))(c), "fmi2Terminate");
        ((void (*)(fmi2Component))function("fmi2FreeInstance"))(c);
    }
    return fflush(stdout) == 0 ? 0 : 1;
}
