// candbc: write the DBC derived from the message table. Usage: candbc [-o FILE]
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "dbc_writer.hpp"
#include "hc_cli.h"

static const char usage_text[] = "usage: candbc [-o FILE]   write the bus DBC (stdout by default)\n";

int main(int argc, char **argv)
{
    if (hc_cli_info(argc, argv, "candbc", usage_text)) {
        return 0;
    }
    try {
        std::string out;
        for (int i = 1; i < argc; ++i) {
            if (std::strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
                out = argv[++i];
            } else {
                return hc_cli_usage_error("candbc", usage_text,
                                          (std::string("unknown argument '") + argv[i] + "'").c_str());
            }
        }
        const std::string text = hc::can::dbc_text();
        if (out.empty()) {
            std::cout << text;
            return std::cout.good() ? 0 : 1;
        }
        const std::string tmp = out + ".tmp";
        {
            std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
            if (!f) {
                throw std::runtime_error(tmp + ": cannot open for writing");
            }
            f << text;
            f.flush();
            if (!f) {
                throw std::runtime_error(tmp + ": write failed");
            }
        }
        if (std::rename(tmp.c_str(), out.c_str()) != 0) {
            throw std::runtime_error(out + ": cannot rename " + tmp + " into place");
        }
        return 0;
    } catch (const std::exception &e) {
        std::cerr << "candbc: " << e.what() << "\n";
        return 1;
    }
}
