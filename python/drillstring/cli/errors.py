"""What the ``drillstring`` command does with an error the user can fix: one line on stderr, exit code 2."""

EXIT_USAGE = 2  # bad command line, case file, name, value or path (argparse uses 2 for usage errors too)


class UserError(Exception):
    """An error caused by the user's input: reported in one line, exit code 2."""
