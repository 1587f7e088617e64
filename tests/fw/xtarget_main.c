/* xtarget_main.c - the determinism probe on a board, printed on its UART. */
#include "board.h"
#include "xtarget.h"

int main(void);

static void emit(const char *line)
{
    while (*line)
        board_putc(*line++);
}

int main(void)
{
    board_init();
    xtarget_probe(emit);
    return 0;
}
