# graspctl, the command-line client.
