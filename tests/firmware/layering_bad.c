/* layering_bad.c: a fixture that breaks the core's layering rules on purpose (stdio, malloc
 * and a writable global); check-layering.sh must reject it. Never linked into anything. */
#include <stdio.h>
#include <stdlib.h>

int layering_bad_counter;

void *layering_bad(void)
{
    layering_bad_counter++;
    printf("%d\n", layering_bad_counter);
    return malloc(16);
}
