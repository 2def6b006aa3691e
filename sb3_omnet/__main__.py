from sb3_omnet.cli import main

main()
