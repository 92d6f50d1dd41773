# Helpers shared by every rule file.


def lander_file(name):
    """The specification file of lander `name`, an input of every job that simulates it."""
    return config["landers"][name]
