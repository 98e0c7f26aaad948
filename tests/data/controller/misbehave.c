/* A Bladed-style test controller for gale's controller-isolation tests (tests/isolation.rs).
 *
 * It flies the NREL 5-MW below rated: generator torque k * w^2 with the baseline's region-2
 * gain (0.0255764 N m/rpm^2 = 2.332287 N m s^2/rad^2), capped at 43,093.55 N m, and pitch 0.
 * Its input file (accINFILE) holds one word and one number: what to do, and the hub wind
 * speed (avrSWAP record 27, m/s) above which to do it on the third call:
 *   none | error | segv | abort | exit | hang   THRESHOLD
 * "error" returns aviFAIL = -1 with a message; "exit" stands for a Fortran STOP (exit code 3).
 * Written for these tests; build: cc -shared -fPIC -O1 misbehave.c -o libmisbehave.so */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int calls = 0;
static char mode[32] = "none";
static float threshold = 1.0e9f;

void DISCON(float *avrSWAP, int *aviFAIL, const char *accINFILE, const char *avcOUTNAME,
            char *avcMSG) {
    (void)avcOUTNAME;
    if (avrSWAP[0] == 0.0f) {
        FILE *f = fopen(accINFILE, "r");
        if (f == NULL || fscanf(f, "%31s %f", mode, &threshold) != 2) {
            strcpy(avcMSG, "misbehave: cannot read the input file");
            *aviFAIL = -1;
            if (f) fclose(f);
            return;
        }
        fclose(f);
    }
    calls += 1;
    if (calls == 3 && avrSWAP[26] > threshold) {
        if (strcmp(mode, "error") == 0) {
            strcpy(avcMSG, "misbehave: failing on purpose");
            *aviFAIL = -1;
            return;
        }
        if (strcmp(mode, "segv") == 0) *(volatile int *)0 = 1; /* a real fault, not raise() */
        if (strcmp(mode, "abort") == 0) abort();
        if (strcmp(mode, "exit") == 0) exit(3);
        if (strcmp(mode, "hang") == 0) for (;;) pause();
    }
    float w = avrSWAP[19];
    float tq = 2.332287f * w * w;
    if (tq > 43093.55f) tq = 43093.55f;
    avrSWAP[46] = tq;
    avrSWAP[41] = avrSWAP[42] = avrSWAP[43] = 0.0f;
    *aviFAIL = 0;
}
