/* uart.h - UART0 of the MPS2 board (ARM CMSDK APB UART at 0x40004000), polled. */
#ifndef RLARM_UART_H
#define RLARM_UART_H

/* Enable transmitter and receiver (the baud divisor matters on hardware only). */
void uart_init(void);

/* Send one byte, waiting while the transmit buffer is full. */
void uart_putc(char c);

/* Send a NUL-terminated string. */
void uart_puts(const char *s);

/* Receive one byte, waiting until one arrives. */
char uart_getc(void);

#endif /* RLARM_UART_H */
