"""The project's own error types: an input the method cannot use. Anything else is a bug.

The command line prints a :class:`RollyawError` as one ``rollyaw ...: error: ...`` line (exit 2) and lets
every other exception show its traceback; the node reports them as refusals. :class:`InputError` is also
a ValueError, so code that guards a numeric conversion keeps working.
"""


class RollyawError(Exception):
    """A user's input (file, argument, value) is unusable; the message says which and why."""


class InputError(RollyawError, ValueError):
    """An input value outside what the method accepts (a non-positive frequency, an unknown case, ...)."""


MAX_EXCERPT = 40       # characters of a user-supplied value quoted in an error message
MAX_MESSAGE = 400      # characters of any refusal reason or diagnostic value


def excerpt(value: object, limit: int = MAX_EXCERPT) -> str:
    """A short, escaped quotation of a user-supplied value for an error message.

    Never quote file content beyond this.

    Parameters
    ----------
    value : object
        The value to quote.
    limit : int
        Most characters of its quotation.

    Returns
    -------
    str
        Its ``repr`` (so control characters and newlines are escaped), cut to ``limit`` characters with '...'
        and the full length.
    """
    text = repr(value)
    if len(text) <= limit:
        return text
    return f'{text[:limit]}... ({len(text)} characters)'


def bounded(message: object, limit: int = MAX_MESSAGE) -> str:
    """``message`` cut to ``limit`` characters (with a marker), for refusal reasons and diagnostic values.

    Parameters
    ----------
    message : object
        The message (converted with ``str``).
    limit : int
        Most characters of the result.

    Returns
    -------
    str
        The message, or its first characters followed by ' ... (truncated)', at most ``limit`` characters.
    """
    message = str(message)
    marker = ' ... (truncated)'
    return message if len(message) <= limit else message[:limit - len(marker)] + marker
