/* gen_commands.h: the subcommands of ewdls-gen (argv[0] = subcommand name). */
#ifndef GEN_COMMANDS_H
#define GEN_COMMANDS_H
int gen_cmd_mobility(int argc, char **argv);
int gen_cmd_build(int argc, char **argv);
int gen_cmd_diff(int argc, char **argv);
int gen_cmd_merge(int argc, char **argv);
#endif
