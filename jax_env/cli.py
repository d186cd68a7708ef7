"""Entry point of the `grasparl` console script: hands argv to the Rust CLI."""

import sys


def main() -> None:
    from jax_env import _grasparl

    sys.exit(_grasparl.run(sys.argv))


if __name__ == "__main__":
    main()
