/* xtarget_main.c - the determinism probe on the MCU, through semihosting. */
#include "semihost.h"
#include "xtarget.h"

int main(void);

int main(void)
{
    xtarget_probe(semihost_write0);
    return 0;
}
