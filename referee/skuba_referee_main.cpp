// skuba-referee: the referee over LCM against a separately running skuba-sim (WIP).
#include <iostream>

#include "referee/referee_options.hpp"

int main(int, char **)
{
    std::cerr << "skuba-referee: not yet\n";
    return 1;
}
