from taskstudio_viser.app import main

main()
